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
from cobotplan.planning.arm.follow import follow_route
from cobotplan.planning.arm.motion import follow_move
from cobotplan.planning.arm.start_poses import OTHER_START_POSES
from cobotplan.planning.results import ArmMotion, Candidate, MovePlan, Outcome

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
            chained = _either_pull(move, plan, bounds, q_start=before.arm.joints[-1])
            if chained is not None and chained.time_s <= plan.time_s:
                out[order[pos]] = chained
                continue
            # no chain forward, or one slowed more than the move's own pose needs: the moves before may
            # end in its own pose instead, where that makes the sequence faster
            back = _backward(by_name, out, order[:pos], plan.arm.joints[0], bounds)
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
    (planning.arm.start_poses), then chained through each sequence like the optimum.
    A route the arm cannot follow gets no trajectory and its failing motion (outcome ARM_INFEASIBLE)."""
    plans = []
    for move in moves:
        route = routes.get(move.name)
        if route is None:
            continue
        # slowed, else (a link blocked) from another start pose, as the plan does
        followed = follow_route(move, route.found, route.outcome, bounds, other_poses=OTHER_START_POSES)
        taken = followed.taken
        arm = ArmMotion(taken.motion.joints, taken.motion.report, taken.stretch, taken.capped) if taken else \
            ArmMotion(followed.first.joints, followed.first.report)
        plans.append(MovePlan(move=move.name, outcome=route.outcome if taken else Outcome.ARM_INFEASIBLE,
                              best=taken.found if taken else None, arm=arm, failure=followed.failure))
    return {p.move: p for p in chain_sequences(moves, plans, bounds)}


def continues(before: MovePlan | None, plan: MovePlan) -> bool:
    """plan starts, with joints, where before ended, with joints (a transition the arm makes at rest)."""
    return (before is not None and before.arm is not None and plan.arm is not None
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
        q_end = back.arm.joints[0]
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

    followed = follow_route(move, plan.best, plan.outcome, bounds, following=following, start_stretch=plan.stretch)
    if not followed.ok:
        return None
    if followed.first.report.ok:   # as it was timed: its stretch stays
        return _joined(move, replace(plan, arm=replace(plan.arm, joints=followed.first.joints,
                                                       report=followed.first.report)), q_start, q_end)
    slowed = followed.taken
    return _joined(move, replace(plan, best=slowed.found, arm=ArmMotion(slowed.motion.joints, slowed.motion.report,
                                                                        slowed.stretch, slowed.capped)), q_start, q_end)


def _joined(move: Move, plan: MovePlan, q_start: np.ndarray | None, q_end: np.ndarray | None) -> MovePlan | None:
    """plan where its joints meet q_start or q_end within one setpoint's step (the IK's first solution can
    land in another pose than the one it started from); else None."""
    from cobotplan.arm.poses import pose_jump

    given, met = (q_start, plan.arm.joints[0]) if q_start is not None else (q_end, plan.arm.joints[-1])
    return None if pose_jump(move.arm, given, met).rad > move.arm.max_joint_step_rad else plan
