"""One move, end to end: seeds, ABC, Nelder-Mead, setpoints, verification, fallback.

This module is what one worker runs; it never imports joblib (the runner is injected).
"""
import time
from dataclasses import dataclass, field, replace
from typing import Callable

import numpy as np

from cobotplan.baselines.manual import manual_trajectory
from cobotplan.model.cell import Move
from cobotplan.optimize.abc import ABCSettings, abc_minimize
from cobotplan.optimize.neldermead import refine
from cobotplan.planning.problem import MoveProblem
from cobotplan.optimize.result import Status, deb_better
from cobotplan.optimize.termination import Termination
from cobotplan.profile.setpoints import Trajectory, interpolate
from cobotplan.verification.checks import VerifyReport, verify_setpoints


@dataclass(frozen=True)
class PlanSettings:
    n_ctrl: int
    order: int
    check_points: int
    iterations: int
    abc: ABCSettings
    restarts: int
    nelder_mead_evaluations: int
    densify_factor: int = 8         # check points x this when a result collides between them
    densify_iterations: int = 1000  # warm-started cycles of the densified search

# (move, stage, iteration, iterations in the stage, best time [s], feasible)
ProgressFn = Callable[[str, str, int, int, float, bool], None]


@dataclass
class MovePlan:
    move: str
    feasible: bool
    outcome: str                 # verified | densified | fallback-straight | fallback-manual | infeasible
    trajectory: Trajectory | None
    control_points: np.ndarray | None
    verification: VerifyReport | None
    evaluations: int
    iterations: int
    wall_s: float
    seed: list[int] = field(default_factory=list)
    manual: Trajectory | None = None
    manual_verification: VerifyReport | None = None
    history: list = field(default_factory=list)

    @property
    def time_s(self) -> float:
        return self.trajectory.duration if self.trajectory is not None else float("nan")


def _verify(move: Move, traj: Trajectory) -> VerifyReport:
    return verify_setpoints(traj.t, traj.xyz, move.limits, move.keepouts, move.start, move.end)


def _optimise(problem: MoveProblem, settings: PlanSettings, termination: Termination, rng: np.random.Generator,
              seeds, progress=None):
    best = None
    for _ in range(settings.restarts):
        res = abc_minimize(problem, settings.abc, termination, rng, seeds, progress)
        if best is None or deb_better(res.fun, res.violation, best.fun, best.violation):
            best = res
        if best.status is Status.LOWER_BOUND:
            return best  # nothing can beat it: no restart, no refinement
    nm = refine(problem, best.x, settings.nelder_mead_evaluations)
    if nm.feasible and nm.fun < best.fun:
        best.x, best.fun = nm.x, nm.fun
    best.nfev += nm.nfev
    return best


def plan_move(move: Move, bounds: np.ndarray, settings: PlanSettings, seed: np.random.SeedSequence,
              progress: ProgressFn | None = None) -> MovePlan:
    start_time = time.perf_counter()
    rng = np.random.default_rng(seed)
    manual = manual_trajectory(move.route, move.limits)
    manual_report = _verify(move, manual)
    problem = MoveProblem(move, settings.n_ctrl, settings.order, bounds, settings.check_points)
    seeds = [problem.straight_seed()]
    if move.waypoints.size:
        seeds.append(problem.route_seed(move.route))
    # no path beats the straight line's time (shortest, no curvature limits): a proven lower bound
    termination = Termination(settings.iterations, problem.straight_time() * (1.0 + 1e-12))

    def reporter(stage: str, total: int):
        return (lambda nit, best, ok: progress(move.name, stage, nit, total, best, ok)) if progress else None

    outcome = "verified"
    res = _optimise(problem, settings, termination, rng, seeds, reporter("search", settings.iterations))
    plan = None
    for attempt in range(2):
        if not res.feasible:
            break
        path = problem.path(res.x)
        traj = interpolate(path, problem.grid.profile(path.ctrl, move.limits))
        report = _verify(move, traj)
        if report.ok:
            plan = (traj, path.ctrl, report)
            break
        # collided between check points: densify the check and continue from the final colony
        outcome = "densified"
        problem = problem.densified(settings.check_points * settings.densify_factor)
        warm = [res.x] + (list(res.population) if res.population is not None else [])
        nfev_before, nit_before = res.nfev, res.nit
        res = _optimise(problem, replace(settings, restarts=1),
                        replace(termination, max_iterations=settings.densify_iterations), rng, warm,
                        reporter("densified", settings.densify_iterations))
        res.nfev += nfev_before
        res.nit += nit_before
    nfev, nit = res.nfev, res.nit
    if plan is None:
        straight = problem.path(problem.straight_seed())
        traj = interpolate(straight, problem.grid.profile(straight.ctrl, move.limits))
        report = _verify(move, traj)
        if report.ok:
            plan, outcome = (traj, straight.ctrl, report), "fallback-straight"
        elif manual_report.ok:
            plan, outcome = (manual, move.route, manual_report), "fallback-manual"
        else:
            outcome = "infeasible"
    traj, ctrl, report = plan if plan else (None, None, None)
    return MovePlan(move.name, plan is not None, outcome, traj, ctrl, report, nfev, nit,
                    time.perf_counter() - start_time, seed_words(seed), manual, manual_report, res.history)


def seed_words(seed: np.random.SeedSequence) -> list[int]:
    """The root entropy and the spawn key: enough to recreate the move's Generator."""
    entropy = seed.entropy if isinstance(seed.entropy, list) else [seed.entropy]
    return [int(e) for e in entropy] + [int(k) for k in seed.spawn_key]


def failed_plan(move: Move, seed: np.random.SeedSequence, why: str) -> MovePlan:
    """A move whose computation never finished (its worker died, twice)."""
    return MovePlan(move.name, False, f"failed: {why}", None, None, None, 0, 0, 0.0, seed_words(seed))
