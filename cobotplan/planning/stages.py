"""The stages of one move's plan. Each returns its own result; none edits another's.

  search     ABC from the seeds (restarts), then Nelder-Mead from the best;
  repair     a best that collides between check points, pushed clear and refined by a local
             evolution strategy with 8x check points and margins padded by 0.1 mm: cheap, and it
             keeps the search's shape (the result is verified at every setpoint like any other);
  densify    and, beside it, the same search warm-started from the final colony, on the densified
             problem (the faster of the two that verifies is kept);
  polish     the best verified result, split finer, refined by the same local search;
  candidates the straight line, the manual route and the roadmap's route, each verified: the
             reported result is the fastest of them and the search's.
"""
from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from cobotplan.optimize.abc import ABCSettings, abc_minimize
from cobotplan.optimize.local_es import LocalESSettings, local_es
from cobotplan.optimize.neldermead import refine
from cobotplan.optimize.result import Status, deb_better
from cobotplan.optimize.termination import Termination
from cobotplan.model.cell import Move
from cobotplan.planning.problem import MoveProblem
from cobotplan.planning.results import Candidate, Outcome, Stage, StageResult, Verified
from cobotplan.profile.profiler import profile_path
from cobotplan.profile.setpoints import Trajectory, interpolate
from cobotplan.verification.checks import VerifyReport, verify_trajectory

IterationCallback = Callable[[int, float, bool], None]  # (cycle, best time [s], feasible)


@dataclass(frozen=True, kw_only=True)
class SearchSettings:
    restarts: int
    abc: ABCSettings
    nelder_mead_evaluations: int


def search(problem: MoveProblem, settings: SearchSettings, termination: Termination, rng: np.random.Generator,
           seeds, progress: IterationCallback | None = None, *, stage: Stage = Stage.SEARCH,
           prior: StageResult | None = None) -> StageResult:
    """ABC `restarts` times (the Deb-best kept), then Nelder-Mead unless the lower bound was reached.
    The problem's audit stops a colony whose best slips through a shape between the check points, and
    a Nelder-Mead result that fails it is no improvement. The runs not kept still count in nfev and
    nit: they were spent."""
    best, spent_nfev, spent_nit = None, 0, 0
    audit = problem.audit()
    for _ in range(settings.restarts):
        res = abc_minimize(problem, settings.abc, termination, rng, seeds, progress, audit=audit)
        spent_nfev, spent_nit = spent_nfev + res.nfev, spent_nit + res.nit
        if best is None or deb_better(res.fun, res.violation, best.fun, best.violation):
            best = res
        if best.status is Status.LOWER_BOUND:
            break  # nothing can beat it: no restart, no refinement
    refinement = None if best.status is Status.LOWER_BOUND else refine(problem, best.x,
                                                                        settings.nelder_mead_evaluations)
    if refinement is not None and refinement.fun < best.fun and not audit.passes(refinement.x):
        # Nelder-Mead slipped through a shape between the check points: no improvement (its evaluations count)
        refinement = replace(refinement, x=best.x, fun=best.fun, message="not kept: it failed the audit")
    return StageResult(stage=stage, problem=problem, search=best, refinement=refinement,
                       prior_nfev=(prior.nfev if prior else 0) + spent_nfev - best.nfev,
                       prior_nit=(prior.nit if prior else 0) + spent_nit - best.nit)


def densify(previous: StageResult, settings: SearchSettings, termination: Termination,
            rng: np.random.Generator, *, check_points: int, iterations: int,
            progress: IterationCallback | None = None) -> StageResult:
    """The search again on the previous problem with `check_points` and the conservative clearance test,
    warm-started from the previous stage's best and colony, for `iterations` cycles, one restart."""
    return search(previous.problem.densified(check_points), replace(settings, restarts=1),
                  replace(termination, max_iterations=iterations), rng, previous.warm_start, progress,
                  stage=Stage.DENSIFIED, prior=previous)


LOCAL_CHECK_PAD_M = 1e-4     # the local stages' margin pad, with 8x check points (MoveProblem.padded)
LOCAL_ES = LocalESSettings(initial_step=5e-4, max_step=2e-3)  # a verified path needs nudges, not jumps


def refine_locally(problem: MoveProblem, x: np.ndarray, rng: np.random.Generator, *, check_points: int,
                   evaluations: int, stage: Stage, prior: StageResult | None = None) -> StageResult:
    """x on the problem with check_points and padded margins, made feasible there and refined by the
    local evolution strategy within `evaluations`; what it finds is verified by the caller."""
    dense = problem.padded(check_points, LOCAL_CHECK_PAD_M)
    return StageResult(stage=stage, problem=dense, search=local_es(dense, x, evaluations, rng, LOCAL_ES),
                       refinement=None, prior_nfev=prior.nfev if prior else 0, prior_nit=prior.nit if prior else 0)


def verify_move(move: Move, traj: Trajectory) -> VerifyReport:
    return verify_trajectory(traj, move.limits, move.keepouts, move.start, move.end)


def timed(problem: MoveProblem, x: np.ndarray) -> Verified:
    """The setpoints of the path x, checked at every one."""
    path = problem.path(x)
    traj = interpolate(path, problem.grid.profile(path.ctrl, problem.move.limits))
    return Verified(traj, path.ctrl, verify_move(problem.move, traj), path.knots)


def ridden(move: Move, found: Verified | None) -> Verified | None:
    """found's path timed by the full profiler (the ride plan too: the search's objective runs the compiled
    plans only), kept where it verifies and is faster."""
    path = found.spline() if found is not None else None
    if path is None:
        return found
    traj = interpolate(path, profile_path(path, move.limits))
    if not traj.duration < found.trajectory.duration:
        return found
    report = verify_move(move, traj)
    return Verified(traj, found.control_points, report, found.knots) if report.ok else found


def candidate_routes(problem: MoveProblem, manual: Trajectory, manual_report: VerifyReport,
                     routes=(), known_routes=()) -> list[Candidate]:
    """Every other route the tool knows for the move, each verified at every setpoint: the straight line,
    the manual route and the roadmap's routes (the interpolating cubic through each). The result is never
    slower than the fastest of them."""
    from cobotplan.baselines.fit import baseline_run

    out = []
    straight = timed(problem, problem.straight_seed())
    if straight.report.ok:
        out.append(Candidate(Outcome.FALLBACK_STRAIGHT, straight))
    if manual_report.ok:
        out.append(Candidate(Outcome.FALLBACK_MANUAL, Verified(manual, problem.move.route, manual_report)))
    polylines = [(Outcome.FALLBACK_ROADMAP, r.points) for r in routes if r.points.shape[0] > 2]
    polylines += [(Outcome.FALLBACK_KNOWN, np.asarray(r, dtype=float)) for r in known_routes]
    for outcome, points in polylines:  # timed exactly as compare times its baselines
        run = baseline_run(outcome.value, problem.move, points, problem.bounds)
        if run.feasible:
            out.append(Candidate(outcome, Verified(run.trajectory, points, run.verification)))
    return out
