"""The search's stand-ins for the arm: the reach shell and the tool envelope hold what they claim."""
import numpy as np

from arm.common import ARM_MINI, gen3
from cobotplan.arm.reach import reach_shell, tool_envelope
from cobotplan.config.cell_schema import CellConfig
from cobotplan.geometry.shapes import Role
from cobotplan.model.cell import build_cell


def test_the_tool_envelope_holds_every_gripper_vertex_at_any_tool_down_pose(rng):
    arm = gen3()
    envelope = tool_envelope(arm)
    shell = reach_shell(arm)
    last = [link for link in arm.links if link.joint == arm.dof - 1]
    assert last, "the Gen3's gripper links hang on joint_7"
    for _ in range(10):
        direction = rng.normal(size=3)
        direction[2] = abs(direction[2])
        target = np.array(shell.centre) + rng.uniform(shell.inner_m + 0.05, shell.outer_m - 0.05) * \
            direction / np.linalg.norm(direction)
        q, residual = arm.solve(target)
        q[-1] += rng.uniform(-np.pi, np.pi)            # any yaw: the envelope is round
        frames = arm.frames(q)[0]
        tool = frames[-1][:3, 3]
        for link in last:
            pose = frames[link.joint] @ link.placement
            world = link.vertices @ pose[:3, :3].T + pose[:3, 3]
            rel = world - tool
            assert np.hypot(rel[:, 0], rel[:, 1]).max() <= envelope.radius_m + 1e-9
            assert rel[:, 2].min() >= -envelope.below_m - 1e-9 and rel[:, 2].max() <= envelope.above_m + 1e-9


def test_every_obstacle_and_the_active_area_get_a_grown_copy_for_the_tool_point():
    cell = build_cell(CellConfig(**ARM_MINI))
    envelope = tool_envelope(cell.arm)
    move = cell.moves[0]
    grown = {s.name: s for s in move.keepouts.shapes if s.role == Role.TOOL_ENVELOPE}
    assert set(grown) == {"block (tool envelope)", "coworker (tool envelope)"}
    x0, y0, z0, x1, y1, z1 = grown["block (tool envelope)"].params
    assert np.allclose([x0, y0, x1, y1], [0.3 - envelope.radius_m, 0.1 - envelope.radius_m,
                                          0.4 + envelope.radius_m, 0.2 + envelope.radius_m])
    assert np.isclose(z1, 0.2 + envelope.below_m)
    robot = {s.name for s in move.keepouts.shapes if s.role == Role.ROBOT}
    assert {"arm reach", "arm keep-out", "arm axis keep-out"} <= robot


def test_points_of_the_shell_are_reachable_and_points_beyond_are_not():
    arm = gen3()
    shell = reach_shell(arm)
    centre = np.array(shell.centre)
    for elevation in np.radians([-30, 0, 30, 45]):
        direction = np.array([np.cos(elevation), 0.0, np.sin(elevation)])
        _, inside = arm.solve(centre + (shell.outer_m - 0.005) * direction)
        _, beyond = arm.solve(centre + (shell.outer_m + 0.08) * direction)
        assert inside < 1e-9 and beyond > 1e-3
