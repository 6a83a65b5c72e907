"""One move, end to end: seeds, search, setpoints, verification, densify or fall back.

This module is what one worker runs; it never imports joblib (the runner is injected).
"""
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from cobotplan.baselines.manual import manual_trajectory
from cobotplan.model.cell import Move
from cobotplan.optimize.abc import ABCSettings
from cobotplan.optimize.termination import Termination
from cobotplan.planning.problem import MoveProblem
from cobotplan.planning.stages import (
    Outcome,
    SearchSettings,
    Stage,
    StageResult,
    densify,
    fall_back,
    search,
    timed,
    verify_move,
)
from cobotplan.profile.setpoints import Trajectory
from cobotplan.verification.checks import VerifyReport

# No path beats the straight line's time (shortest, no curvature limits): reaching it ends the search.
# The relative slack only absorbs rounding between two evaluations of the same time.
LOWER_BOUND_SLACK = 1e-12


@dataclass(frozen=True, kw_only=True)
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
    densify_attempts: int = 1       # densified searches before falling back

    @property
    def search(self) -> SearchSettings:
        return SearchSettings(restarts=self.restarts, abc=self.abc,
                              nelder_mead_evaluations=self.nelder_mead_evaluations)


# (move, stage, cycle, cycles in the stage, best time [s], feasible): what workers report while they run
ProgressFn = Callable[[str, str, int, int, float, bool], None]


@dataclass(frozen=True, kw_only=True)
class MovePlan:
    move: str
    feasible: bool
    outcome: Outcome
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
    failure: str | None = None      # why a FAILED move never finished

    @property
    def time_s(self) -> float:
        return self.trajectory.duration if self.trajectory is not None else float("nan")

    @property
    def outcome_text(self) -> str:
        return f"{self.outcome.value}: {self.failure}" if self.outcome is Outcome.FAILED else self.outcome.value


def plan_move(move: Move, bounds: np.ndarray, settings: PlanSettings, seed: np.random.SeedSequence,
              progress: ProgressFn | None = None) -> MovePlan:
    start_time = time.perf_counter()
    rng = np.random.default_rng(seed)
    manual = manual_trajectory(move.route, move.limits)
    manual_report = verify_move(move, manual)
    problem = MoveProblem(move, settings.n_ctrl, settings.order, bounds, settings.check_points)
    seeds = [problem.straight_seed()]
    if move.waypoints.size:
        seeds.append(problem.route_seed(move.route))
    termination = Termination(settings.iterations, problem.straight_time() * (1.0 + LOWER_BOUND_SLACK))

    def reporter(stage: Stage, total: int):
        return (lambda nit, best, ok: progress(move.name, stage.value, nit, total, best, ok)) if progress else None

    result: StageResult = search(problem, settings.search, termination, rng, seeds,
                                 reporter(Stage.SEARCH, settings.iterations))
    found, outcome = None, Outcome.VERIFIED
    for attempt in range(settings.densify_attempts + 1):
        if not result.feasible:
            break
        candidate = timed(result.problem, result.x)
        if candidate.report.ok:
            found = candidate
            break
        if attempt == settings.densify_attempts:
            break
        # collided between check points: densify the check and continue from the final colony
        outcome = Outcome.DENSIFIED
        result = densify(result, settings.search, termination, rng,
                         check_points=settings.check_points * settings.densify_factor,
                         iterations=settings.densify_iterations,
                         progress=reporter(Stage.DENSIFIED, settings.densify_iterations))
    if found is None:
        fallback = fall_back(result.problem, manual, manual_report)
        outcome, found = fallback.outcome, fallback.found
    return MovePlan(move=move.name, feasible=found is not None, outcome=outcome,
                    trajectory=found.trajectory if found else None,
                    control_points=found.control_points if found else None,
                    verification=found.report if found else None, evaluations=result.nfev, iterations=result.nit,
                    wall_s=time.perf_counter() - start_time, seed=seed_words(seed), manual=manual,
                    manual_verification=manual_report, history=result.search.history)


def seed_words(seed: np.random.SeedSequence) -> list[int]:
    """The root entropy and the spawn key: enough to recreate the move's Generator."""
    entropy = seed.entropy if isinstance(seed.entropy, list) else [seed.entropy]
    return [int(e) for e in entropy] + [int(k) for k in seed.spawn_key]


def failed_plan(move: Move, seed: np.random.SeedSequence, why: str) -> MovePlan:
    """A move whose computation never finished (its worker died, twice)."""
    return MovePlan(move=move.name, feasible=False, outcome=Outcome.FAILED, trajectory=None, control_points=None,
                    verification=None, evaluations=0, iterations=0, wall_s=0.0, seed=seed_words(seed), failure=why)
