"""A route a link blocks from its start pose, followed from another pose: at the start, or along the route."""
import pytest

from cobotplan.arm.checks import check_joints
from cobotplan.arm.poses import SAME_POSE_RAD, other_start_poses, pose_jump, start_pose
from cobotplan.baselines.fit import baseline_run
from cobotplan.config.cell_schema import CellConfig
from cobotplan.model.cell import build_cell
from cobotplan.planning.arm.motion import follow_move
from cobotplan.planning.results import Outcome, Verified
from cobotplan.planning.stages import verify_move
from cobotplan.planning.arm.start_poses import from_other_poses, through_poses_along
from tests.arm.common import POSTS, POSTS_ROUTE

@pytest.fixture(scope="module")
def blocked_route():
    cell = build_cell(CellConfig.model_validate(POSTS))
    move = cell.moves[0]
    run = baseline_run(Outcome.FALLBACK_ROADMAP.value, move, POSTS_ROUTE, cell.bounds)
    assert run.feasible, run.outcome   # the tool takes it
    return cell, move, Verified(run.trajectory, POSTS_ROUTE, run.verification)


def _starts(move):
    """start_pose's and every other start pose from_other_poses tries first."""
    return (start_pose(move.arm, move.start, move.keepouts.shapes),) + \
        other_start_poses(move.arm, move.start, move.keepouts.shapes)


def _followed_and_checked(move, slowed):
    traj, joints = slowed.found.trajectory, slowed.motion.joints
    assert verify_move(move, traj).ok    # the tool's own limits and clearance still hold
    assert check_joints(move.arm, traj.t, joints, traj.xyz, move.keepouts.shapes).ok
    return joints


def test_a_route_no_start_pose_leads_round_a_post_is_followed_through_a_pose_at_the_post(blocked_route):
    cell, move, found = blocked_route
    assert follow_move(move, found.trajectory).report.link_blocked   # from the start point's own pose
    slowed = through_poses_along(move, found, Outcome.FALLBACK_ROADMAP, cell.bounds)
    assert slowed is not None
    joints = _followed_and_checked(move, slowed)
    # it starts in a pose of its own, none of the start poses
    assert all(pose_jump(move.arm, s.joints, joints[0]).rad >= SAME_POSE_RAD for s in _starts(move))


def test_from_other_poses_goes_along_the_route_where_no_start_pose_serves(blocked_route):
    """No start pose leads the arm round the post, slowed or not: from_other_poses goes on to the poses
    along the route, and its result starts in none of the start poses; with no poses to try (0), none."""
    cell, move, found = blocked_route
    slowed = from_other_poses(move, found, Outcome.FALLBACK_ROADMAP, cell.bounds)
    assert slowed is not None
    joints = _followed_and_checked(move, slowed)
    assert all(pose_jump(move.arm, s.joints, joints[0]).rad >= SAME_POSE_RAD for s in _starts(move))
    assert from_other_poses(move, found, Outcome.FALLBACK_ROADMAP, cell.bounds, poses=0) is None


def test_a_pose_the_screen_finds_blocked_is_blocked_at_every_setpoint(blocked_route):
    """The screen skips a start pose whose links it finds deeper than SCREEN_BLOCKED_M in a margin: followed
    at every setpoint, such a pose must be blocked too (else the skip would lose a route)."""
    from cobotplan.arm.sweep import SWEEP_PAD_M, ArmSweep
    from cobotplan.arm.via import SCREEN_BLOCKED_M, screened_depth

    _, move, found = blocked_route
    traj = found.trajectory
    sweep = ArmSweep(move.arm, move.keepouts.shapes, move.limits.v_max)
    skipped = [p for p in _starts(move)
               if screened_depth(sweep, traj.xyz, p.joints, p.joints) > SCREEN_BLOCKED_M]
    assert skipped   # the post blocks some start poses deeply
    for pose in skipped:
        motion = follow_move(move, traj, q_start=pose.joints, rest=pose.joints)
        assert motion.report.link_blocked and motion.report.min_link_clearance_m < -(SCREEN_BLOCKED_M - SWEEP_PAD_M)
