"""One move, end to end: seeds, ABC, Nelder-Mead, setpoints, verification, fallback.

This module is what one worker runs; it never imports joblib (the runner is injected).
"""
import time
from dataclasses import dataclass, field

import numpy as np

from cobotplan.baselines.manual import manual_trajectory
from cobotplan.cell import Move
from cobotplan.optimize.abc import ABCSettings, MaxIterations, abc_minimize
from cobotplan.optimize.neldermead import refine
from cobotplan.optimize.problem import MoveProblem
from cobotplan.optimize.result import deb_better
from cobotplan.profile.setpoints import Trajectory, interpolate
from cobotplan.verify import VerifyReport, verify_setpoints


@dataclass(frozen=True)
class PlanSettings:
    n_ctrl: int
    order: int
    check_points: int
    iterations: int
    abc: ABCSettings
    restarts: int
    nelder_mead_evaluations: int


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


def _optimise(problem: MoveProblem, settings: PlanSettings, rng: np.random.Generator, seeds):
    best = None
    for _ in range(settings.restarts):
        res = abc_minimize(problem, settings.abc, MaxIterations(settings.iterations), rng, seeds)
        if best is None or deb_better(res.fun, res.violation, best.fun, best.violation):
            best = res
    nm = refine(problem, best.x, settings.nelder_mead_evaluations)
    if nm.feasible and nm.fun < best.fun:
        best.x, best.fun = nm.x, nm.fun
    best.nfev += nm.nfev
    return best


def plan_move(move: Move, bounds: np.ndarray, settings: PlanSettings, seed: np.random.SeedSequence) -> MovePlan:
    start_time = time.perf_counter()
    rng = np.random.default_rng(seed)
    manual = manual_trajectory(move.route, move.limits)
    manual_report = _verify(move, manual)
    problem = MoveProblem(move, settings.n_ctrl, settings.order, bounds, settings.check_points)
    seeds = [problem.straight_seed()]
    if move.waypoints.size:
        seeds.append(problem.route_seed(move.route))
    outcome = "verified"
    res = _optimise(problem, settings, rng, seeds)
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
        # collided between check points: densify the check and re-optimise once
        outcome = "densified"
        problem = problem.densified(settings.check_points * 8)
        res = _optimise(problem, settings, rng, seeds + [res.x])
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
                    time.perf_counter() - start_time, list(seed.entropy if isinstance(seed.entropy, list) else [seed.entropy]) + list(seed.spawn_key),
                    manual, manual_report, res.history)
