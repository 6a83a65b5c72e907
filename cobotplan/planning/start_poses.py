"""A route the arm follows on no timing from its start pose, tried from other poses of its redundant joint.

From the start point's own pose (arm.checks.start_pose) the IK's null space pulls toward that pose, and
a link can meet a shape on the way however slowly the route is run. With the tool at the same point, a
7-joint arm has other poses (arm.checks.other_start_poses), and from one of them the elbow can pass the
other side of a post. The plan and compare's baselines both go through here, so the optimum and every
baseline get the same chances.
"""
import numpy as np

from cobotplan.model.cell import Move
from cobotplan.planning.retime import Slowed, Slowing, try_slowing
from cobotplan.planning.stages import Outcome, Verified, follow_move

OTHER_START_POSES = 12   # tried per route, the clearest first


def followed(move: Move, found: Verified, outcome: Outcome, bounds: np.ndarray,
             pose: np.ndarray | None = None) -> Slowing:
    """found as the arm follows it from pose, the IK pulled toward pose (None: the start point's own pose),
    slowed where a joint is too fast; Slowing.slowed is what the arm follows (stretch 1: as it is)."""
    def following(m: Move, traj):
        return follow_move(m, traj, q_start=pose, rest=pose)

    motion = following(move, found.trajectory)
    if motion.report.ok:
        return Slowing(Slowed(found, motion, 1.0), motion, 1.0)
    return try_slowing(move, found, outcome, bounds, motion, following)


def from_other_poses(move: Move, found: Verified, outcome: Outcome, bounds: np.ndarray,
                     poses: int = OTHER_START_POSES) -> Slowed | None:
    """The fastest of found as the arm follows it from each of `poses` other start poses (slowed where need
    be); None where it follows it from none."""
    from cobotplan.arm.checks import other_start_poses

    best = None
    for pose in other_start_poses(move.arm, move.start, move.keepouts.shapes)[:poses]:
        slowed = followed(move, found, outcome, bounds, pose.joints).slowed
        if slowed is not None and (best is None or slowed.found.trajectory.duration < best.found.trajectory.duration):
            best = slowed
    return best
