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
from enum import Enum
from typing import Callable

import numpy as np

from cobotplan.optimize.abc import ABCSettings, abc_minimize
from cobotplan.optimize.local_es import LocalESSettings, local_es
from cobotplan.optimize.neldermead import refine
from cobotplan.optimize.result import OptimizeResult, Status, deb_better
from cobotplan.optimize.termination import Termination
from cobotplan.model.cell import Move
from cobotplan.planning.problem import MoveProblem
from cobotplan.profile.setpoints import Trajectory, interpolate
from cobotplan.verification.checks import VerifyReport, verify_trajectory

IterationCallback = Callable[[int, float, bool], None]  # (cycle, best time [s], feasible)


class Stage(str, Enum):
    SEARCH = "search"
    REPAIRED = "repaired"
    DENSIFIED = "densified"
    POLISHED = "polished"


@dataclass(frozen=True, kw_only=True)
class SearchSettings:
    restarts: int
    abc: ABCSettings
    nelder_mead_evaluations: int


@dataclass(frozen=True, kw_only=True)
class StageResult:
    """One stage: its best ABC run and the Nelder-Mead refinement of it (None at the lower bound).

    nfev and nit count this stage and the stages before it (prior_nfev, prior_nit: those stages and this
    stage's restarts that were not kept)."""

    stage: Stage
    problem: MoveProblem              # the problem this stage solved (densify changes it)
    search: OptimizeResult
    refinement: OptimizeResult | None
    prior_nfev: int = 0
    prior_nit: int = 0

    @property
    def improved(self) -> bool:
        r = self.refinement
        return r is not None and r.feasible and r.fun < self.search.fun

    @property
    def x(self) -> np.ndarray:
        return self.refinement.x if self.improved else self.search.x

    @property
    def fun(self) -> float:
        return self.refinement.fun if self.improved else self.search.fun

    @property
    def feasible(self) -> bool:
        return self.search.feasible

    @property
    def nfev(self) -> int:
        return self.prior_nfev + self.search.nfev + (self.refinement.nfev if self.refinement else 0)

    @property
    def nit(self) -> int:
        return self.prior_nit + self.search.nit

    @property
    def warm_start(self) -> list[np.ndarray]:
        """The best point and the final colony: where a follow-up search starts."""
        pop = self.search.population
        return [self.x] + (list(pop) if pop is not None else [])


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


@dataclass(frozen=True)
class Verified:
    """A trajectory with the path it follows, checked at every setpoint."""

    trajectory: Trajectory
    control_points: np.ndarray      # a B-spline's control points (with knots), or a polyline's points
    report: VerifyReport
    knots: np.ndarray | None = None  # None: control_points is a polyline (the path passes through it)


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


def follow_move(move: Move, traj: Trajectory, q_start: np.ndarray | None = None, q_end: np.ndarray | None = None,
                rest: np.ndarray | None = None):
    """The arm's joints along a trajectory, checked at every setpoint (see arm.checks); the first from
    q_start (where the move before left the arm) or else from the start point's own pose; with q_end,
    followed backward so that the last are q_end (where the next move starts); pulled toward rest at the
    pace of the move's speed limit, whatever the trajectory's timing (a slowed route's joints take the
    same path)."""
    from cobotplan.arm.checks import follow

    return follow(move.arm, traj.t, traj.xyz, move.keepouts.shapes, move.limits.v_max, q_start, q_end, rest)


def move_sweep(move: Move, pad_m: float | None = None):
    """The links' sweep proxy for the move's routes (arm.sweep.ArmSweep): its IK pulls as follow_move's
    does, at the pace of the move's speed limit; every margin padded by pad_m (None: the sweep's own pad)."""
    from cobotplan.arm.sweep import SWEEP_PAD_M, ArmSweep

    return ArmSweep(move.arm, move.keepouts.shapes, move.limits.v_max, SWEEP_PAD_M if pad_m is None else pad_m)


def start_pose_blocked(move: Move) -> str | None:
    """Why no route of the move can be followed from its start point's own pose (see arm.checks); None: clear."""
    from cobotplan.arm.checks import start_pose_blocked as blocked

    return blocked(move.arm, move.start, move.keepouts.shapes)


def timed(problem: MoveProblem, x: np.ndarray) -> Verified:
    """The setpoints of the path x, checked at every one."""
    path = problem.path(x)
    traj = interpolate(path, problem.grid.profile(path.ctrl, problem.move.limits))
    return Verified(traj, path.ctrl, verify_move(problem.move, traj), path.knots)


class Outcome(str, Enum):
    """How a move's reported trajectory was found."""

    VERIFIED = "verified"                     # the search's best, verified at every setpoint
    REPAIRED = "repaired"                     # the search's best collided between checks; its local repair won
    DENSIFIED = "densified"                   # ... and the densified search beat the repair (or the repair failed)
    FALLBACK_STRAIGHT = "fallback-straight"   # no search result verified; the straight line did
    FALLBACK_MANUAL = "fallback-manual"       # no search result verified; the manual route did, fastest
    FALLBACK_ROADMAP = "fallback-roadmap"     # no search result verified; the roadmap route did, fastest
    FALLBACK_KNOWN = "fallback-known-route"   # no search result verified; another planner's route did, fastest
    MANUAL_FASTER = "manual-faster"           # the search verified, but the manual route was faster
    ROADMAP_FASTER = "roadmap-faster"         # the search verified, but the roadmap route was faster
    STRAIGHT_FASTER = "straight-faster"       # the search verified, but the straight line was faster
    KNOWN_FASTER = "known-route-faster"       # the search verified, but another planner's route was faster
    ARM_REPAIRED = "arm-repaired"             # a link kept the arm off the faster routes; a search that sees the links won
    INFEASIBLE = "infeasible"                 # nothing verified: no trajectory
    ARM_INFEASIBLE = "arm-infeasible"         # the tool's routes verified, but the arm can follow none of them
    FAILED = "failed"                         # the computation never finished (see MovePlan.failure)

    @property
    def faster(self) -> "Outcome":
        """The outcome of this fallback route when it beat a verified search result (any other: itself)."""
        return {Outcome.FALLBACK_STRAIGHT: Outcome.STRAIGHT_FASTER, Outcome.FALLBACK_MANUAL: Outcome.MANUAL_FASTER,
                Outcome.FALLBACK_ROADMAP: Outcome.ROADMAP_FASTER,
                Outcome.FALLBACK_KNOWN: Outcome.KNOWN_FASTER}.get(self, self)


@dataclass(frozen=True)
class Candidate:
    outcome: Outcome   # FALLBACK_STRAIGHT, FALLBACK_MANUAL, FALLBACK_ROADMAP, FALLBACK_KNOWN or ARM_REPAIRED
    found: Verified

    @property
    def level(self) -> int:
        """The control-point count reported with it: a fallback route is not a search result (0)."""
        return len(self.found.control_points) if self.outcome is Outcome.ARM_REPAIRED else 0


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
