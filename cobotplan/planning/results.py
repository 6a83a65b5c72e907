"""The named results of one move's planning: stages, verified routes, candidates, the escalation.

`plan` and the arm's choice (planning.arm) both read these; neither imports the other for them.
"""
import math
from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING

import numpy as np

from cobotplan.optimize.result import OptimizeResult
from cobotplan.path.bspline import BSpline
from cobotplan.planning.problem import MoveProblem
from cobotplan.profile.setpoints import Trajectory
from cobotplan.verification.checks import VerifyReport

if TYPE_CHECKING:
    from cobotplan.arm.checks import ArmReport


class Stage(str, Enum):
    SEARCH = "search"
    REPAIRED = "repaired"
    DENSIFIED = "densified"
    POLISHED = "polished"


@dataclass(frozen=True)
class Verified:
    """A trajectory with the path it follows, checked at every setpoint."""

    trajectory: Trajectory
    control_points: np.ndarray      # a B-spline's control points (with knots), or a polyline's points
    report: VerifyReport
    knots: np.ndarray | None = None  # None: control_points is a polyline (the path passes through it)

    def spline(self) -> BSpline | None:
        """The B-spline the trajectory follows (None: a polyline)."""
        if self.knots is None:
            return None
        ctrl = np.asarray(self.control_points, dtype=float)
        return BSpline(ctrl, len(self.knots) - len(ctrl), self.knots)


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


@dataclass(frozen=True)
class Escalation:
    """The best verified search result over the control-point levels tried (None: none verified)."""

    problem: MoveProblem       # the last level's problem
    best: Verified | None
    outcome: Outcome
    level: int                 # the control-point count of best (0: none)
    nfev: int
    nit: int
    history: list


@dataclass(frozen=True)
class Ranked:
    """A route in the race for a move: what was found, how, and its control-point level (0: not a search result)."""

    found: Verified
    outcome: Outcome
    level: int


def ranked_routes(searched: Escalation, candidates) -> list[Ranked]:
    """The search's best and every candidate, fastest first."""
    ranked = [Ranked(searched.best, searched.outcome, searched.level)] if searched.best is not None else []
    ranked += [Ranked(c.found, c.outcome, c.level) for c in candidates]
    return sorted(ranked, key=lambda r: r.found.trajectory.duration)


def slowed_text(stretch: float, capped: bool) -> str:
    """How a route was slowed so that the arm follows it, as the outcome says."""
    where = " (where they bind)" if capped else ""
    return f"slowed x{stretch:.4f} for the arm's joint and payload limits{where}"


@dataclass(frozen=True)
class ArmMotion:
    """The arm along a move's trajectory: its joints at every setpoint, checked (see arm.checks)."""

    joints: np.ndarray                 # (n, dof) rad
    report: "ArmReport"
    stretch: float = 1.0               # the time stretch that let the arm follow (1: none; see planning.arm.retime)
    capped: bool = False               # ... slowed only where the joints need it (retime.joint_caps)


@dataclass(frozen=True)
class ManualRoute:
    """The cell's manual route, timed segment by segment with a rest at every waypoint, and checked."""

    trajectory: Trajectory
    verification: VerifyReport
    arm: ArmMotion | None = None       # with an arm: the arm along it as timed

    @property
    def ok(self) -> bool:
        """Clear, within the limits and (with an arm) joint-feasible."""
        return bool(self.verification.ok and (self.arm is None or self.arm.report.ok))


@dataclass(frozen=True, kw_only=True)
class SearchStats:
    evaluations: int = 0               # objective evaluations, every stage and arm search included
    iterations: int = 0
    wall_s: float = 0.0
    history: list = field(default_factory=list)
    level: int = 0                     # the control-point count of the reported path (0: not a search result)


@dataclass(frozen=True, kw_only=True)
class MoveBounds:
    lower_bound_s: float = math.nan      # the straight line's time: no path is faster
    route_estimate_s: float = math.nan   # the shortest known collision-free route, timed as a straight move
    route_length_m: float = math.nan
    unslowed_straight_of_path_s: float = math.nan  # a straight move as long as the reported path, own limits


@dataclass(frozen=True, kw_only=True)
class MovePlan:
    """One move's plan: the best verified trajectory and its path, the arm along it, the manual route,
    what the search spent, and the move's bounds."""

    move: str
    outcome: Outcome
    best: Verified | None              # None: no trajectory (see failure)
    arm: ArmMotion | None = None       # with best None: the arm along the route it failed on, if any
    manual: ManualRoute | None = None
    search: SearchStats = SearchStats()
    bounds: MoveBounds = MoveBounds()
    failure: str | None = None         # why an infeasible or FAILED move has no trajectory
    seed: list[int] = field(default_factory=list)

    @property
    def feasible(self) -> bool:
        return self.best is not None

    @property
    def trajectory(self) -> Trajectory | None:
        return self.best.trajectory if self.best is not None else None

    @property
    def time_s(self) -> float:
        return self.best.trajectory.duration if self.best is not None else math.nan

    @property
    def stretch(self) -> float:
        return self.arm.stretch if self.arm is not None else 1.0

    @property
    def straight_of_path_s(self) -> float:
        """A straight move as long as the reported path, slowed alike: its time without bends (a time
        stretch by k makes a straight move k times as long, up to the period)."""
        return self.bounds.unslowed_straight_of_path_s * self.stretch

    @property
    def manual_ok(self) -> bool | None:
        """The manual route clear, within the limits and (with an arm) joint-feasible; None: no manual route."""
        return None if self.manual is None else self.manual.ok

    @property
    def outcome_text(self) -> str:
        if self.outcome in (Outcome.FAILED, Outcome.ARM_INFEASIBLE) and self.failure:
            return f"{self.outcome.value}: {self.failure}"
        if self.stretch > 1.0:
            return f"{self.outcome.value}, {slowed_text(self.stretch, self.arm.capped)}"
        return self.outcome.value
