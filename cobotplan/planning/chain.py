"""The moves of a sequence chained in joint space: each followed from where the move before left the arm.

A move is planned on its own (in parallel with the others), its arm followed from the start point's
own pose (IK from home). A 7-joint arm reaches a point in many poses, and the move before may leave
it in another: the real arm cannot jump between them. So once every move is planned, each sequence
is followed again in order, every move from the previous move's last joints (same point, tool at
rest). A route the arm then follows too fast is slowed (retime), further than it was where needed.
Where the arm still cannot follow it from there, the move keeps its own-pose joints, and the report
names the pose change the arm would have to make at rest (output.report.pose_jumps).
"""
from dataclasses import replace

import numpy as np

from cobotplan.model.cell import Move
from cobotplan.planning.plan import MovePlan
from cobotplan.planning.retime import try_slowing
from cobotplan.planning.stages import Verified, follow_move

SAME_POINT_M = 1e-9   # a move continues the previous one where it starts within this of its end


def chain_sequences(moves: tuple[Move, ...], plans: list[MovePlan], bounds: np.ndarray) -> list[MovePlan]:
    """plans (in the order of moves, or a subset of them), each sequence's followed in order from the joints
    the move before left; a move with no move before it at its start point keeps its own."""
    by_name = {m.name: m for m in moves}
    last: dict[str, MovePlan] = {}
    out = []
    for plan in plans:
        move = by_name[plan.move]
        before = last.get(move.sequence)
        if continues(before, plan) and move.arm is not None:
            plan = _follow_from(move, plan, before.joints[-1], bounds)
        out.append(plan)
        last[move.sequence] = plan
    return out


def continues(before: MovePlan | None, plan: MovePlan) -> bool:
    """plan starts, with joints, where before ended, with joints (a transition the arm makes at rest)."""
    return (before is not None and before.joints is not None and plan.joints is not None
            and plan.trajectory is not None and before.trajectory is not None
            and float(np.linalg.norm(before.trajectory.xyz[-1] - plan.trajectory.xyz[0])) <= SAME_POINT_M)


def _follow_from(move: Move, plan: MovePlan, q_start: np.ndarray, bounds: np.ndarray) -> MovePlan:
    """plan followed from q_start (slowed if need be), or plan as it was where the arm cannot follow it so."""
    def from_start(m: Move, traj):
        return follow_move(m, traj, q_start)

    motion = from_start(move, plan.trajectory)
    if motion.report.ok:
        return replace(plan, joints=motion.joints, arm_report=motion.report)
    found = Verified(plan.trajectory, plan.control_points, plan.verification, plan.knots)
    slowing = try_slowing(move, found, plan.outcome, bounds, motion, from_start, start_stretch=plan.arm_stretch)
    if slowing.slowed is None:
        return plan
    slowed = slowing.slowed
    return replace(plan, trajectory=slowed.found.trajectory, verification=slowed.found.report,
                   joints=slowed.motion.joints, arm_report=slowed.motion.report, arm_stretch=slowed.stretch)
