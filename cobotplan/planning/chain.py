"""The moves of a sequence chained in joint space, so that the arm never has to jump between poses.

A move is planned on its own (in parallel with the others), its arm followed from the start point's
own pose (arm.checks.start_pose). A 7-joint arm reaches a point in many poses, and the move before may
leave it in another: the real arm cannot jump between them. So once every move is planned, each
sequence is followed again in order, every move from the previous move's last joints (same point,
tool at rest), the IK pulled toward home or, where that fails, toward the pose it arrived in. A route
the arm then follows too fast is slowed (retime), further than it was where needed.

Where the arm cannot follow a move from there, or only slowed more than from its own start pose, the
moves before it are followed backward instead, the last of them from this move's own start pose: IK
from the end of each path to its start, so that each move ends exactly in the pose the next one starts
in. That is kept only if every one of them passes, and (where the chain forward served, slowed) only if
it makes those moves faster in all. Else the move keeps its own-pose joints, and the report names the
pose change the arm would have to make at rest (output.report.pose_jumps).

A baseline's routes (compare) go through the same: each followed from its start pose, slowed where a
joint is too fast, from other start poses where a link blocks it (as the plan does), then chained
(follow_routes), so that its cycle is the one the arm could run.
"""
from dataclasses import replace

import numpy as np

from cobotplan.model.cell import Move
from cobotplan.planning.plan import MovePlan
from cobotplan.planning.arm_repair import link_blocked
from cobotplan.planning.retime import try_slowing, why_not_followed
from cobotplan.planning.stages import Candidate, Outcome, Verified, follow_move
from cobotplan.planning.start_poses import from_other_poses, no_other_pose

SAME_POINT_M = 1e-9   # a move continues the previous one where it starts within this of its end


def chain_sequences(moves: tuple[Move, ...], plans: list[MovePlan], bounds: np.ndarray) -> list[MovePlan]:
    """plans (in the order of moves, or a subset of them), each sequence's followed in order from the joints
    the move before left (or those before followed backward to it); a move with no move before it at its
    start point keeps its own."""
    by_name = {m.name: m for m in moves}
    out = list(plans)
    chains: dict[str, list[int]] = {}
    for i, plan in enumerate(out):
        chains.setdefault(by_name[plan.move].sequence, []).append(i)
    for order in chains.values():
        for pos in range(1, len(order)):
            before, plan = out[order[pos - 1]], out[order[pos]]
            move = by_name[plan.move]
            if move.arm is None or not continues(before, plan):
                continue
            chained = _either_pull(move, plan, bounds, q_start=before.joints[-1])
            if chained is not None and chained.time_s <= plan.time_s:
                out[order[pos]] = chained
                continue
            # no chain forward, or one slowed more than the move's own pose needs: the moves before may
            # end in its own pose instead, where that makes the sequence faster
            back = _backward(by_name, out, order[:pos], plan.joints[0], bounds)
            if chained is not None and (not back or _total(back.values()) + plan.time_s >=
                                        _total(out[i] for i in back) + chained.time_s):
                out[order[pos]] = chained
                continue
            for i, moved in back.items():
                out[i] = moved
    return out


def _total(plans) -> float:
    return float(sum(p.time_s for p in plans))


def follow_routes(moves: tuple[Move, ...], routes: dict[str, Candidate], bounds: np.ndarray) -> dict[str, MovePlan]:
    """Per move with a route the tool can take (a baseline's), the arm along it: followed from the move's
    start pose, slowed where a joint is too fast, else, where a link blocks it, from other start poses
    (planning.start_poses), then chained through each sequence like the optimum.
    A route the arm cannot follow gets no trajectory and its failing motion (outcome ARM_INFEASIBLE)."""
    plans = []
    for move in moves:
        route = routes.get(move.name)
        if route is None:
            continue
        found, motion, stretch, capped = route.found, follow_move(move, route.found.trajectory), 1.0, False
        failure = None
        if not motion.report.ok:   # slowed, else (a link blocked) from another start pose, as the plan does
            slowing = try_slowing(move, found, route.outcome, bounds, motion, follow_move)
            slowed, failure = slowing.slowed, why_not_followed(motion, slowing)
            if slowed is None and (link_blocked(motion.report) or link_blocked(slowing.last.report)):
                slowed = from_other_poses(move, found, route.outcome, bounds)
                failure += no_other_pose(move, found)
            if slowed is not None:
                found, motion, stretch, capped, failure = slowed.found, slowed.motion, slowed.stretch, slowed.capped, None
        ok = motion.report.ok
        plans.append(MovePlan(move=move.name, feasible=ok, outcome=route.outcome if ok else Outcome.ARM_INFEASIBLE,
                              trajectory=found.trajectory if ok else None, control_points=found.control_points,
                              knots=found.knots, verification=found.report, evaluations=0, iterations=0, wall_s=0.0,
                              joints=motion.joints, arm_report=motion.report, arm_stretch=stretch, arm_capped=capped,
                              failure=failure))
    return {p.move: p for p in chain_sequences(moves, plans, bounds)}


def continues(before: MovePlan | None, plan: MovePlan) -> bool:
    """plan starts, with joints, where before ended, with joints (a transition the arm makes at rest)."""
    return (before is not None and before.joints is not None and plan.joints is not None
            and plan.trajectory is not None and before.trajectory is not None
            and float(np.linalg.norm(before.trajectory.xyz[-1] - plan.trajectory.xyz[0])) <= SAME_POINT_M)


def _backward(by_name: dict[str, Move], plans: list[MovePlan], earlier: list[int], q_end: np.ndarray,
              bounds: np.ndarray) -> dict[int, MovePlan]:
    """The moves at the indices `earlier`, last first, each followed backward to end where the next starts
    (the last: in q_end), back to the first or to a move the one before does not continue; {} where the arm
    cannot follow one of them so."""
    found: dict[int, MovePlan] = {}
    for k in range(len(earlier) - 1, -1, -1):
        plan = plans[earlier[k]]
        back = _either_pull(by_name[plan.move], plan, bounds, q_end=q_end)
        if back is None:
            return {}
        found[earlier[k]] = back
        q_end = back.joints[0]
        if k == 0 or not continues(plans[earlier[k - 1]], plan):
            break
    return found


def _either_pull(move: Move, plan: MovePlan, bounds: np.ndarray, q_start: np.ndarray | None = None,
                 q_end: np.ndarray | None = None) -> MovePlan | None:
    """plan followed from q_start or backward to q_end, the IK pulled toward home, or else toward that pose
    itself (where home's pull swings the elbow back into a shape that pose kept it clear of)."""
    given = q_start if q_start is not None else q_end
    for rest in (None, given):
        followed = _followed(move, plan, bounds, q_start, q_end, rest)
        if followed is not None:
            return followed
    return None


def _followed(move: Move, plan: MovePlan, bounds: np.ndarray, q_start: np.ndarray | None,
              q_end: np.ndarray | None, rest: np.ndarray | None) -> MovePlan | None:
    """plan followed from q_start or backward to q_end (slowed if need be); None where the arm cannot follow it so."""
    def following(m: Move, traj):
        return follow_move(m, traj, q_start=q_start, q_end=q_end, rest=rest)

    motion = following(move, plan.trajectory)
    if motion.report.ok:
        return _joined(move, replace(plan, joints=motion.joints, arm_report=motion.report), q_start, q_end)
    found = Verified(plan.trajectory, plan.control_points, plan.verification, plan.knots)
    slowing = try_slowing(move, found, plan.outcome, bounds, motion, following, start_stretch=plan.arm_stretch)
    if slowing.slowed is None:
        return None
    slowed = slowing.slowed
    return _joined(move, replace(plan, trajectory=slowed.found.trajectory, verification=slowed.found.report,
                                 joints=slowed.motion.joints, arm_report=slowed.motion.report,
                                 arm_stretch=slowed.stretch, arm_capped=slowed.capped), q_start, q_end)


def _joined(move: Move, plan: MovePlan, q_start: np.ndarray | None, q_end: np.ndarray | None) -> MovePlan | None:
    """plan where its joints meet q_start or q_end within one setpoint's step (the IK's first solution can
    land in another pose than the one it started from); else None."""
    from cobotplan.arm.checks import pose_jump

    given, met = (q_start, plan.joints[0]) if q_start is not None else (q_end, plan.joints[-1])
    return None if pose_jump(move.arm, given, met).rad > move.arm.max_joint_step_rad else plan
