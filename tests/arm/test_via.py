"""Poses along a route (arm.via): screened, ordered, and where none is clear, said so."""
import numpy as np

from cobotplan.arm.via import SCREEN_BLOCKED_M, pose_gap, via_poses
from cobotplan.config.cell_schema import CellConfig
from cobotplan.model.cell import build_cell
from tests.arm.common import ARM_MINI, POSTS, POSTS_ROUTE

# a lamp round the midpoint of ARM_MINI's line P to Q: at 50 % of the line every pose's gripper is in it
MIDPOINT_LAMP = {"shape": "sphere", "name": "lamp", "center": [0.25, 0.25, 0.3], "radius": 0.03, "margin": 0.02}


def _line(cell_config: dict):
    cell = build_cell(CellConfig.model_validate(cell_config))
    move = cell.moves[0]
    xyz = np.linspace(move.start, move.end, 400)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xyz, axis=0), axis=1))])
    return move, np.linspace(0.0, 2.0, len(xyz)), xyz, s


def test_where_no_pose_keeps_the_links_clear_the_first_such_point_is_named():
    move, _, xyz, s = _line({**ARM_MINI, "obstacles": ARM_MINI["obstacles"] + [MIDPOINT_LAMP]})
    gap = pose_gap(move.arm, xyz, s, move.keepouts.shapes)
    # 20 and 35 % have clear poses; 50 % is the first without, within a setpoint of the lamp's centre
    assert gap is not None and gap.startswith("at 50 % of the route, (") and "no pose of the arm" in gap, gap
    named = np.array([float(v) for v in gap.split("(")[1].split(")")[0].split(", ")])
    assert np.linalg.norm(named - MIDPOINT_LAMP["center"]) < 2 * np.linalg.norm(xyz[1] - xyz[0]) + 1e-3, gap


def test_without_the_lamp_every_point_has_a_clear_pose():
    move, _, xyz, s = _line(ARM_MINI)
    assert pose_gap(move.arm, xyz, s, move.keepouts.shapes) is None


def test_via_poses_come_shallowest_first_and_none_the_screen_finds_blocked():
    cell = build_cell(CellConfig.model_validate(POSTS))
    move = cell.moves[0]
    xyz = np.vstack([np.linspace(a, b, 300, endpoint=False) for a, b in zip(POSTS_ROUTE[:-1], POSTS_ROUTE[1:])]
                    + [POSTS_ROUTE[-1:]])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xyz, axis=0), axis=1))])
    poses = via_poses(move.arm, xyz, s, move.keepouts.shapes, move.limits.v_max)
    depths = [p.depth_m for p in poses]
    assert poses and depths == sorted(depths) and max(depths) <= SCREEN_BLOCKED_M
    for p in poses[:3]:   # each start pose is the arm at the route's start point, tool down
        assert np.linalg.norm(move.arm.tool_pose(p.start)[:3, 3] - xyz[0]) < 1e-6
        assert np.linalg.norm(move.arm.tool_pose(p.via)[:3, 3] - xyz[np.searchsorted(s, p.fraction * s[-1])]) < 1e-6
