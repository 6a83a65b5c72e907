"""One move, end to end: seeds, search, setpoints, verification, densify or fall back.

This module is what one worker runs; it never imports joblib (the runner is injected).
"""
import time
from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from cobotplan.baselines.manual import manual_trajectory
from cobotplan.model.cell import Move
from cobotplan.optimize.abc import ABCSettings
from cobotplan.optimize.termination import Termination
from cobotplan.planning.problem import MoveProblem
from cobotplan.planning.arm.choice import choose_for_arm
from cobotplan.planning.arm.pace import PACE_REPAIR_EVALUATIONS
from cobotplan.planning.arm.repair import ARM_REPAIR_EVALUATIONS
from cobotplan.planning.arm.motion import follow_move, start_pose_blocked
from cobotplan.planning.results import (
    ArmMotion,
    Escalation,
    ManualRoute,
    MoveBounds,
    MovePlan,
    Outcome,
    SearchStats,
    Stage,
    StageResult,
    Verified,
)
from cobotplan.planning.stages import (
    SearchSettings,
    candidate_routes,
    densify,
    refine_locally,
    ridden,
    search,
    timed,
    verify_move,
)
from cobotplan.planning.roadmap import Route, distinct_routes
from cobotplan.planning.arm.start_poses import OTHER_START_POSES
from cobotplan.profile.setpoints import Trajectory
from cobotplan.verification.checks import VerifyReport

# No path beats the straight line's time (shortest, no curvature limits): reaching it ends the search.
# The relative slack only absorbs rounding between two evaluations of the same time.
LOWER_BOUND_SLACK = 1e-12


def at_lower_bound(duration_s: float, lower_bound_s: float, dt: float) -> bool:
    """A trajectory at the straight line's time: its duration is a whole number of periods, so within one
    of the bound nothing is faster (no finer level or polish can gain)."""
    return duration_s <= lower_bound_s + dt


# control-point counts tried in turn when the config says `auto` (8 is the paper's)
AUTO_CONTROL_POINTS = (8, 12, 16, 24)
# escalate while the best verified time is more than this above the route estimate ...
ESCALATE_ABOVE_ESTIMATE = 0.02
# ... and each finer level gains at least this fraction
ESCALATE_MIN_GAIN = 0.005
# the polish splits every span of the best level's spline in two (with `auto`; a fixed count stays): the
# knots stay evenly spread, where splitting only some spans was measured to leave it slower; up to
POLISH_MAX_CONTROL_POINTS = 32
# ... by this many independent local searches sharing the budget (a local search lands unevenly)
POLISH_STARTS = 3
ROUTE_PERTURBATIONS, ROUTE_PERTURBATION_M = 6, 0.01  # seeds scattered around the roadmap route
ROUTE_STREAM = 7  # the roadmap's Generator: its own child of the move's seed, apart from the search's
LOCAL_STREAM = 8  # the repair's and the polish's: adding them leaves the colony's stream as it was
ARM_STREAM = 9    # the search for a route a link does not block (arm_repair)
PACE_STREAM = 10  # the search for a route the joints need slowed less (arm_pace)


@dataclass(frozen=True, kw_only=True)
class PlanSettings:
    control_points: tuple[int, ...]   # one count, or the escalation levels (`auto`)
    order: int
    check_points: int
    iterations: int
    abc: ABCSettings
    restarts: int
    nelder_mead_evaluations: int
    densify_factor: int = 8         # check points x this when a result collides between them
    densify_iterations: int = 1000  # warm-started cycles of the densified search
    densify_attempts: int = 1       # densified searches before falling back
    repair_evaluations: int = 8000  # local search that pushes a colliding best clear (0: densify at once)
    polish_evaluations: int = 24000  # local searches from the best verified result, split finer (0: none)
    stall_iterations: int | None = None  # cycles without improvement that end a search (None: the full budget)
    arm_repair_evaluations: int = ARM_REPAIR_EVALUATIONS  # per start, where a link blocks the arm (0: no repair)
    other_start_poses: int = OTHER_START_POSES  # where a link blocks a faster route from the start pose (0: none)
    pace_repair_evaluations: int = PACE_REPAIR_EVALUATIONS  # per start, where the arm needs a route slowed (0: none)

    @property
    def dense_check_points(self) -> int:
        """The check points of the stages after a collision between them (repair, densify, polish)."""
        return self.check_points * self.densify_factor

    @property
    def search(self) -> SearchSettings:
        return SearchSettings(restarts=self.restarts, abc=self.abc,
                              nelder_mead_evaluations=self.nelder_mead_evaluations)


# (move, stage, cycle, cycles in the stage, best time [s], feasible): what workers report while they run
ProgressFn = Callable[[str, str, int, int, float, bool], None]


def plan_move(move: Move, bounds: np.ndarray, settings: PlanSettings, seed: np.random.SeedSequence,
              progress: ProgressFn | None = None, known_routes: tuple[np.ndarray, ...] = ()) -> MovePlan:
    """Search at each control-point level (warm-started from the last), keep the fastest verified
    result among it and every route the tool knows (straight line, manual, roadmap, known_routes)."""
    start_time = time.perf_counter()
    rng = np.random.default_rng(seed)
    manual = manual_trajectory(move.route, move.limits)
    manual_report = verify_move(move, manual)
    problem = MoveProblem(move, settings.control_points[0], settings.order, bounds, settings.check_points)
    lower_bound = problem.straight_time()
    # the straight line itself when it is clear, else the roadmap's distinct routes, shortest taut first, or ()
    routes = distinct_routes(move.start, move.end, bounds, move.keepouts,
                             np.random.default_rng(_stream(seed, ROUTE_STREAM)))

    if move.arm is not None and (blocked := start_pose_blocked(move)) is not None:
        # every pose the arm can start in has a link in a margin: no route helps, so none is searched
        return _not_searched(move, f"not searched: {blocked}", manual, manual_report, problem, routes, seed,
                             start_time)

    def reporter(stage: Stage, total: int):
        return (lambda nit, best, ok: progress(move.name, stage.value, nit, total, best, ok)) if progress else None

    local_rng = np.random.default_rng(_stream(seed, LOCAL_STREAM))
    searched = _polish(_escalate(problem, settings, rng, local_rng, routes, known_routes, lower_bound, reporter),
                       settings, local_rng, lower_bound)
    searched = replace(searched, best=ridden(move, searched.best))
    candidates = candidate_routes(searched.problem, manual, manual_report, routes, known_routes)
    route_length, estimate = _route_estimate(searched.problem, routes, candidates)
    arm = choose_for_arm(move, searched, candidates, bounds, repair_evaluations=settings.arm_repair_evaluations,
                         pace_evaluations=settings.pace_repair_evaluations,
                         dense_check_points=settings.dense_check_points, other_start_poses=settings.other_start_poses,
                         repair_rng=np.random.default_rng(_stream(seed, ARM_STREAM)),
                         pace_rng=np.random.default_rng(_stream(seed, PACE_STREAM)))
    best, level = arm.best, arm.level
    unbent = searched.problem.straight_time_of_length(float(best.trajectory.s[-1])) if best else float("nan")
    return MovePlan(move=move.name, outcome=arm.outcome, failure=arm.failure, best=best,
                    arm=ArmMotion(arm.joints, arm.report, arm.stretch, arm.capped) if arm.report is not None else None,
                    manual=_manual_route(move, manual, manual_report),
                    search=SearchStats(evaluations=searched.nfev + arm.nfev, iterations=searched.nit,
                                       wall_s=time.perf_counter() - start_time, history=searched.history, level=level),
                    bounds=MoveBounds(lower_bound_s=lower_bound, route_estimate_s=estimate, route_length_m=route_length,
                                      unslowed_straight_of_path_s=unbent),
                    seed=seed_words(seed))


def _manual_route(move: Move, manual: Trajectory, report: VerifyReport) -> ManualRoute:
    """The manual route as timed, and with an arm, the arm along it."""
    if move.arm is None:
        return ManualRoute(manual, report)
    motion = follow_move(move, manual)
    return ManualRoute(manual, report, ArmMotion(motion.joints, motion.report))


def _not_searched(move: Move, failure: str, manual: Trajectory, manual_report: VerifyReport, problem: MoveProblem,
                  routes: tuple[Route, ...], seed: np.random.SeedSequence, start_time: float) -> MovePlan:
    """The plan of a move no route of which the arm can follow: its bounds and manual route, no trajectory."""
    route_length, estimate = _route_estimate(problem, routes, [])
    return MovePlan(move=move.name, outcome=Outcome.ARM_INFEASIBLE, failure=failure, best=None,
                    manual=_manual_route(move, manual, manual_report),
                    search=SearchStats(wall_s=time.perf_counter() - start_time),
                    bounds=MoveBounds(lower_bound_s=problem.straight_time(), route_estimate_s=estimate,
                                      route_length_m=route_length),
                    seed=seed_words(seed))


def _escalate(problem: MoveProblem, settings: PlanSettings, rng: np.random.Generator, local_rng: np.random.Generator,
              routes: tuple[Route, ...], known_routes, lower_bound: float, reporter) -> Escalation:
    """Search at each level while the best is infeasible, more than ESCALATE_ABOVE_ESTIMATE above the
    roadmap's shortest route (pulled tight, timed as a straight move), and the last level gained ESCALATE_MIN_GAIN."""
    termination = Termination(settings.iterations, lower_bound * (1.0 + LOWER_BOUND_SLACK),
                              stall_iterations=settings.stall_iterations)
    target = problem.straight_time_of_length(routes[0].taut_length_m) if routes else float("nan")
    best, outcome, level, nfev, nit, history = None, Outcome.INFEASIBLE, 0, 0, 0, []
    warm: np.ndarray | None = None
    for k, n_ctrl in enumerate(settings.control_points):
        if k:
            problem, warm = problem.refined(n_ctrl, warm)
        seeds = _seeds(problem, routes, known_routes, warm, rng)
        # a finer level starts from the coarser one's result: the finer levels share half the budget
        iterations = settings.iterations if k == 0 else max(settings.iterations // (2 * (len(settings.control_points) - 1)), 1)
        searched = _search_level(problem, settings, replace(termination, max_iterations=iterations), rng, local_rng,
                                 seeds, reporter)
        found, result = searched.found, searched.stage
        nfev, nit, history = nfev + result.nfev, nit + result.nit, history + result.search.history
        before = best.trajectory.duration if best is not None else np.inf
        if found is not None and found.trajectory.duration < before:
            best, outcome, level = found, searched.outcome, n_ctrl
        warm = result.x if found is None else _inner(found)
        if best is not None and (at_lower_bound(best.trajectory.duration, lower_bound, problem.move.limits.dt) or
                                 best.trajectory.duration <= target * (1 + ESCALATE_ABOVE_ESTIMATE) or
                                 best.trajectory.duration > before * (1 - ESCALATE_MIN_GAIN)):
            break  # good enough, or the finer level no longer pays
    return Escalation(problem, best, outcome, level, nfev, nit, history)


def _polish(searched: Escalation, settings: PlanSettings, rng: np.random.Generator, lower_bound: float) -> Escalation:
    """The best verified search result refined by the local evolution strategy (8x check points, padded
    margins) POLISH_STARTS times, every span split in two first when the count is `auto`: a finer
    spline follows tight turns better, and a local search keeps the shape, as a colony may not. The
    fastest that verifies is kept if it is faster."""
    best = searched.best
    if best is None or settings.polish_evaluations <= 0 or \
            at_lower_bound(best.trajectory.duration, lower_bound, searched.problem.move.limits.dt):
        return searched
    level = MoveProblem(searched.problem.move, searched.level, settings.order, searched.problem.bounds,
                        settings.check_points, searched.problem.grid.settings, knots=best.knots)
    x = _inner(best)
    finer = 2 * searched.level - (settings.order - 1)  # one new knot in every span
    if len(settings.control_points) > 1 and finer <= POLISH_MAX_CONTROL_POINTS:
        level, x = level.refined(finer, x)
    runs = [refine_locally(level, x, rng, check_points=settings.dense_check_points,
                           evaluations=settings.polish_evaluations // POLISH_STARTS, stage=Stage.POLISHED)
            for _ in range(POLISH_STARTS)]
    nfev = searched.nfev + sum(r.nfev for r in runs)
    for result in sorted((r for r in runs if r.feasible and r.fun < best.trajectory.duration), key=lambda r: r.fun):
        found = timed(result.problem, result.x)
        if found.report.ok and found.trajectory.duration < best.trajectory.duration:
            return replace(searched, best=found, level=result.problem.n_ctrl, nfev=nfev)
    return replace(searched, nfev=nfev)


def _route_estimate(problem: MoveProblem, routes: tuple[Route, ...], candidates) -> tuple[float, float]:
    """The shortest collision-free route known besides the optimum (the roadmap's pulled tight, or a
    verified candidate's: the optimum's own length would make the estimate its own echo), and its time
    as a straight move."""
    lengths = [r.taut_length_m for r in routes] + [float(c.found.trajectory.s[-1]) for c in candidates]
    if not lengths:
        return float("nan"), float("nan")
    return min(lengths), problem.straight_time_of_length(min(lengths))


def _stream(seed: np.random.SeedSequence, key: int) -> np.random.SeedSequence:
    return np.random.SeedSequence(seed.entropy, spawn_key=tuple(seed.spawn_key) + (key,))


def _inner(found: Verified) -> np.ndarray:
    return found.control_points[1:-1].ravel()


def _seeds(problem: MoveProblem, routes: tuple[Route, ...], known_routes, warm: np.ndarray | None,
           rng: np.random.Generator) -> list[np.ndarray]:
    """The coarser level's result, the straight line, the manual route, every route found (the roadmap's
    each way round, pulled snug, and known_routes), the roadmap's routes as found, then perturbations
    of the snug shortest: the colony takes as many as it has food sources, so the expendable come last."""
    move = problem.move
    seeds = ([warm] if warm is not None else []) + [problem.straight_seed()]
    if move.waypoints.size:
        seeds.append(problem.route_seed(move.route))
    detours = [r for r in routes if r.points.shape[0] > 2]
    snug = [problem.route_seed(r.snug) for r in detours]
    seeds += snug + [problem.route_seed(r) for r in known_routes] + [problem.route_seed(r.points) for r in detours]
    if snug:
        seeds += [np.clip(snug[0] + rng.normal(0.0, ROUTE_PERTURBATION_M, snug[0].shape), problem.lower,
                          problem.upper) for _ in range(ROUTE_PERTURBATIONS)]
    return seeds
@dataclass(frozen=True)
class LevelResult:
    """One control-point level's search: its verified result (None: none verified) and the stage it came from,
    which counts every evaluation of the level."""

    found: Verified | None
    outcome: Outcome          # INFEASIBLE with None
    stage: StageResult


def _search_level(problem, settings: PlanSettings, termination, rng, local_rng, seeds, reporter) -> LevelResult:
    """Search; if its best collides between check points, both repair it locally (local_rng: the colony's
    stream stays as it was) and densify the search, and keep the faster that verifies."""
    result: StageResult = search(problem, settings.search, termination, rng, seeds,
                                 reporter(Stage.SEARCH, termination.max_iterations))
    if not result.feasible:
        return LevelResult(None, Outcome.INFEASIBLE, result)
    found = timed(result.problem, result.x)
    if found.report.ok:
        return LevelResult(found, Outcome.VERIFIED, result)
    dense = settings.dense_check_points
    stages, verified = [], []
    if settings.repair_evaluations > 0:
        stages.append(refine_locally(result.problem, result.x, local_rng, check_points=dense,
                                     evaluations=settings.repair_evaluations, stage=Stage.REPAIRED, prior=result))
        if stages[-1].feasible:
            verified.append(LevelResult(timed(stages[-1].problem, stages[-1].x), Outcome.REPAIRED, stages[-1]))
    last = result
    for _ in range(settings.densify_attempts):
        last = densify(last, settings.search, termination, rng, check_points=dense,
                       iterations=settings.densify_iterations,
                       progress=reporter(Stage.DENSIFIED, settings.densify_iterations))
        stages.append(last)
        if not last.feasible:
            break
        verified.append(LevelResult(timed(last.problem, last.x), Outcome.DENSIFIED, last))
        if verified[-1].found.report.ok:
            break
    verified = [v for v in verified if v.found.report.ok]
    if not verified:
        return LevelResult(None, Outcome.INFEASIBLE, _counting(last, stages, result))
    best = min(verified, key=lambda v: v.found.trajectory.duration)
    return replace(best, stage=_counting(best.stage, stages, result))


def _counting(chosen: StageResult, stages: list[StageResult], base: StageResult) -> StageResult:
    """chosen, with the evaluations of the other stages that followed base added to its count."""
    others = sum(s.nfev - base.nfev for s in stages if s is not chosen)
    return replace(chosen, prior_nfev=chosen.prior_nfev + others)


def seed_words(seed: np.random.SeedSequence) -> list[int]:
    """The root entropy and the spawn key: enough to recreate the move's Generator."""
    entropy = seed.entropy if isinstance(seed.entropy, list) else [seed.entropy]
    return [int(e) for e in entropy] + [int(k) for k in seed.spawn_key]


def failed_plan(move: Move, seed: np.random.SeedSequence, why: str) -> MovePlan:
    """A move whose computation never finished (its worker died, twice)."""
    return MovePlan(move=move.name, outcome=Outcome.FAILED, best=None, seed=seed_words(seed), failure=why)
