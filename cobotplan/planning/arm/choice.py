"""Which of a move's routes the arm follows: the fastest it can, slowed, repaired or from another pose.

The search's best and every candidate route (straight line, manual, roadmap, known routes) are ranked
by time. Without an arm the fastest wins. With one, each is followed in turn (slowed where a joint is
too fast, planning.arm.retime); where the joints make the fastest the arm follows more than 5 % slower than
a route they were too fast on, a local search for a route they need slowed less runs (planning.arm.pace);
where a link blocks faster routes, a local search for a route it does not block (planning.arm.repair),
then other start poses of the redundant joint (planning.arm.start_poses). A path the tool can take but the
arm cannot never wins.
"""
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from cobotplan.model.cell import Move
from cobotplan.planning.arm.repair import repair_for_arm
from cobotplan.planning.arm.follow import follow_route
from cobotplan.planning.results import Candidate, Escalation, Outcome, Ranked, Verified, ranked_routes
from cobotplan.planning.arm.start_poses import from_other_poses, no_other_pose

if TYPE_CHECKING:
    from cobotplan.arm.checks import ArmReport


@dataclass(frozen=True)
class ArmChoice:
    """The fastest verified result the arm can follow (without an arm: the fastest verified result)."""

    best: Verified | None
    outcome: Outcome
    level: int
    joints: np.ndarray | None = None
    report: "ArmReport | None" = None
    failure: str | None = None      # why the arm follows none (the fastest's first failure)
    stretch: float = 1.0            # best was slowed by this time stretch so that the arm can follow it
    capped: bool = False            # ... only where the joints need it (retime.joint_caps)
    blocked: tuple = ()             # the routes faster than best on which a link blocks the arm, fastest first
    too_fast: tuple = ()            # the routes (best's own too) on which a joint moved too fast, fastest first
    nfev: int = 0                   # objective evaluations the arm repairs spent


# link-blocked routes tried from other start poses: the fastest few, and every route a baseline takes (so
# that compare's baselines, which get other poses too, never beat the optimum by them)
OTHER_POSE_ROUTES = 3
BASELINE_ROUTE_OUTCOMES = (Outcome.FALLBACK_MANUAL, Outcome.FALLBACK_KNOWN)


def follow_from_other_poses(move: Move, searched: Escalation, candidates, blocked, bounds: np.ndarray,
                             poses: int) -> ArmChoice | None:
    """The fastest of the blocked routes (the OTHER_POSE_ROUTES fastest, and the baselines' routes) as the
    arm follows it from one of `poses` other start poses (planning.arm.start_poses), slowed where need be;
    None where it follows none of them so."""
    tried = [r for r in ranked_routes(searched, candidates) if any(r.found is b for b in blocked)]
    tried = tried[:OTHER_POSE_ROUTES] + [r for r in tried[OTHER_POSE_ROUTES:] if r.outcome in BASELINE_ROUTE_OUTCOMES]
    best = None
    for r in tried:
        slowed = from_other_poses(move, r.found, r.outcome, bounds, poses)
        if slowed is not None and (best is None or slowed.found.trajectory.duration < best.best.trajectory.duration):
            beat_search = searched.best is not None and r.found is not searched.best
            best = ArmChoice(slowed.found, r.outcome.faster if beat_search else r.outcome, r.level,
                             joints=slowed.motion.joints, report=slowed.motion.report, stretch=slowed.stretch,
                             capped=slowed.capped)
    return best


def follow_fastest(move: Move, searched: Escalation, candidates, bounds: np.ndarray) -> ArmChoice:
    """The search's best and every candidate route, fastest first; with an arm, the fastest it can follow,
    where a route on which a joint moves too fast counts slowed until the arm can follow it (follow_route).
    A path the tool can take but the arm cannot never wins."""
    ranked = ranked_routes(searched, candidates)

    def named(r: Ranked, faster_only: bool = True) -> ArmChoice:
        beat_search = searched.best is not None and r.found is not searched.best and \
            (not faster_only or r.found.trajectory.duration < searched.best.trajectory.duration)
        return ArmChoice(r.found, r.outcome.faster if beat_search else r.outcome, r.level)

    if move.arm is None:
        return named(ranked[0]) if ranked else ArmChoice(None, searched.outcome, 0)
    failure, fastest, blocked, fast = None, None, [], []
    for r in ranked:
        if fastest is not None and r.found.trajectory.duration >= fastest[0].found.trajectory.duration:
            break  # no route this slow can beat the fastest slowed one
        followed = follow_route(move, r.found, r.outcome, bounds)
        if followed.first.report.ok:   # followed as timed
            return replace(named(r), joints=followed.first.joints, report=followed.first.report,
                           blocked=tuple(blocked), too_fast=tuple(fast))
        if failure is None:
            failure = f"the arm cannot follow the fastest route ({r.outcome.value}): {followed.failure}"
        if followed.link_blocked and r.outcome is not Outcome.ARM_REPAIRED:
            blocked.append(r.found)
        if followed.too_fast and r.outcome is not Outcome.ARM_REPAIRED:
            fast.append(r.found)
        slowed = followed.taken
        if slowed is not None and (fastest is None or slowed.found.trajectory.duration < fastest[0].found.trajectory.duration):
            fastest = (slowed, r)
    if fastest is not None:
        slowed, r = fastest
        # a fallback route that won here beat every followable version of a verified search result
        return replace(named(r, faster_only=False), best=slowed.found, joints=slowed.motion.joints,
                       report=slowed.motion.report, stretch=slowed.stretch, capped=slowed.capped,
                       blocked=tuple(b for b in blocked if b.trajectory.duration < slowed.found.trajectory.duration),
                       too_fast=tuple(fast))
    return ArmChoice(None, Outcome.ARM_INFEASIBLE if ranked else searched.outcome, 0, failure=failure,
                     blocked=tuple(blocked), too_fast=tuple(fast))


def joints_cost_time(arm: ArmChoice) -> bool:
    """A joint was too fast on a route, and the route the arm follows (that one slowed, or a slower one
    followed as timed) takes more than PACE_REPAIR_ABOVE times it, or none serves: worth the pace search."""
    from cobotplan.planning.arm.pace import PACE_REPAIR_ABOVE

    if not arm.too_fast:
        return False
    return arm.best is None or arm.best.trajectory.duration > PACE_REPAIR_ABOVE * arm.too_fast[0].trajectory.duration


def choose_for_arm(move: Move, searched: Escalation, candidates: list[Candidate], bounds: np.ndarray, *,
                   repair_evaluations: int, pace_evaluations: int, dense_check_points: int, other_start_poses: int,
                   repair_rng: np.random.Generator, pace_rng: np.random.Generator) -> ArmChoice:
    """The fastest route the arm follows (follow_fastest); where it takes more than PACE_REPAIR_ABOVE times
    the fastest route on which a joint was too fast (it is that route slowed, or a slower one), or none
    serves and a joint was too fast, also the routes that need less slowing (planning.arm.pace,
    pace_evaluations per start, 0: none); where a link blocks faster ones, also the arm repair's routes
    (repair_evaluations per start, 0: none; both join candidates) and the blocked routes from other start
    poses (other_start_poses of them, 0: none). A failure says why none serves. The move's start pose
    is clear (plan_move searches no move whose start pose has a link in a margin)."""
    from cobotplan.planning.arm.pace import repair_for_pace

    def joined(found: list, arm: ArmChoice) -> ArmChoice:
        """An arm search's routes join the candidates, and the race is run again (none found: arm as it was)."""
        if not found:
            return arm
        candidates.extend(Candidate(Outcome.ARM_REPAIRED, f) for f in found)
        return follow_fastest(move, searched, candidates, bounds)

    arm = follow_fastest(move, searched, candidates, bounds)
    nfev = 0
    if pace_evaluations > 0 and joints_cost_time(arm):
        paced = repair_for_pace(move, list(arm.too_fast), searched.problem, pace_rng, dense_check_points,
                                pace_evaluations)
        nfev += paced.nfev
        arm = joined(paced.found, arm)
    if arm.blocked and repair_evaluations > 0:
        repair = repair_for_arm(move, list(arm.blocked), searched.problem, bounds, repair_rng, dense_check_points,
                                repair_evaluations)
        nfev += repair.nfev
        arm = joined(repair.found, arm)
    if arm.blocked and other_start_poses > 0:
        # a link meets a shape on a faster route from the start pose: the elbow may pass the other side
        other = follow_from_other_poses(move, searched, candidates, arm.blocked, bounds, other_start_poses)
        if other is not None and (arm.best is None or other.best.trajectory.duration < arm.best.trajectory.duration):
            arm = other
        elif arm.best is None and arm.failure is not None:
            arm = replace(arm, failure=arm.failure + no_other_pose(move, arm.blocked[0]))
    return replace(arm, nfev=nfev)
