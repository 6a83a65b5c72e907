"""A route the arm follows on no timing from its start pose, tried from other poses of its redundant joint.

From the start point's own pose (arm.checks.start_pose) the IK's null space pulls toward that pose, and
a link can meet a shape on the way however slowly the route is run. With the tool at the same point, a
7-joint arm has other poses (arm.checks.other_start_poses), and from one of them the elbow can pass the
other side of a post. Where none serves, a pose taken along the route, where it passes the post, may
(arm.via): the route is followed from the start pose IK backward from it arrives in. The plan and
compare's baselines both go through here, so the optimum and every baseline get the same chances.
"""
from typing import TYPE_CHECKING

import numpy as np

from cobotplan.model.cell import Move
from cobotplan.planning.arm.retime import Slowed, Slowing, try_slowing
from cobotplan.planning.arm.motion import follow_move, move_sweep
from cobotplan.planning.results import Outcome, Verified

if TYPE_CHECKING:
    from cobotplan.arm.follow import JointMotion

OTHER_START_POSES = 12   # tried per route, the clearest first
# where no start pose serves, poses along the route (arm.via):
VIA_FOLLOWED = 6          # the shallowest by the screen, followed at every setpoint
VIA_SLOWED = 3            # of those whose links then pass clear, the clearest this many are slowed


def followed(move: Move, found: Verified, outcome: Outcome, bounds: np.ndarray, pose: np.ndarray | None = None,
             rest: np.ndarray | None = None, motion: "JointMotion | None" = None, slow: bool = True) -> Slowing:
    """found as the arm follows it from pose, the IK pulled toward rest (None: pose itself; pose None: the
    start point's own pose), slowed where a joint is too fast (unless slow is False); Slowing.slowed is
    what the arm follows (stretch 1: as it is). motion: found as already followed so."""
    toward = pose if rest is None else rest

    def following(m: Move, traj):
        return follow_move(m, traj, q_start=pose, rest=toward)

    motion = following(move, found.trajectory) if motion is None else motion
    if motion.report.ok:
        return Slowing(Slowed(found, motion, 1.0), motion, 1.0)
    if not slow:
        return Slowing(None, motion, 1.0)
    return try_slowing(move, found, outcome, bounds, motion, following)


def from_other_poses(move: Move, found: Verified, outcome: Outcome, bounds: np.ndarray,
                     poses: int = OTHER_START_POSES, slow: bool = True) -> Slowed | None:
    """The fastest of found as the arm follows it from each of `poses` other start poses (slowed where need
    be; those the arm sweep's screen finds blocked are not followed), else through a pose along it; None
    where it follows it from none."""
    from cobotplan.arm.poses import other_start_poses
    from cobotplan.arm.via import SCREEN_BLOCKED_M, screened_depth

    traj, best = found.trajectory, None
    sweep = move_sweep(move)
    for pose in other_start_poses(move.arm, move.start, move.keepouts.shapes)[:poses]:
        if screened_depth(sweep, traj.xyz, pose.joints, pose.joints) > SCREEN_BLOCKED_M:
            continue   # a link is deep in a margin on the way: slowing will not clear it
        best = _faster(best, followed(move, found, outcome, bounds, pose.joints, slow=slow).slowed)
    return best if best is not None or poses <= 0 else through_poses_along(move, found, outcome, bounds, slow)


def through_poses_along(move: Move, found: Verified, outcome: Outcome, bounds: np.ndarray,
                        slow: bool = True) -> Slowed | None:
    """found as the arm follows it from the start pose of a pose along it (arm.via), pulled toward that pose:
    of the VIA_FOLLOWED shallowest by the screen, one the arm follows as timed wins at once; else the
    VIA_SLOWED whose links pass clearest are slowed, and the fastest kept."""
    from cobotplan.arm.via import via_poses

    traj = found.trajectory
    clear = []
    for pose in via_poses(move.arm, traj.xyz, traj.s, move.keepouts.shapes, move.limits.v_max)[:VIA_FOLLOWED]:
        motion = follow_move(move, traj, q_start=pose.start, rest=pose.via)
        if motion.report.ok:
            return Slowed(found, motion, 1.0)
        if not motion.report.link_blocked:
            clear.append((motion.report.min_link_clearance_m, pose, motion))
    best = None
    for _, pose, motion in sorted(clear, key=lambda c: -c[0])[:VIA_SLOWED if slow else 0]:
        best = _faster(best, followed(move, found, outcome, bounds, pose.start, rest=pose.via, motion=motion).slowed)
    return best


def _faster(best: Slowed | None, other: Slowed | None) -> Slowed | None:
    if other is not None and (best is None or other.found.trajectory.duration < best.found.trajectory.duration):
        return other
    return best


def no_other_pose(move: Move, found: Verified) -> str:
    """What a failure adds once no other pose served found: that, and where along it no pose is clear."""
    from cobotplan.arm.via import pose_gap

    traj = found.trajectory
    gap = pose_gap(move.arm, traj.xyz, traj.s, move.keepouts.shapes)
    return "; nor from another start pose" + (f"; {gap}" if gap else "")
