"""What a run writes to summary.json, as named types. `to_json()` gives the file's content."""
from dataclasses import dataclass, field, fields
from enum import Enum


def _plain(value):
    """A field's value as JSON data: nested summaries by their own to_json, enums by their value."""
    if isinstance(value, _Json):
        return value.to_json()
    if isinstance(value, Enum):
        return value.value
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return type(value)(_plain(v) for v in value)
    return value


class _Json:
    # fields left out of the JSON while None (a cell without an arm writes what it always wrote)
    _OMIT_NONE: tuple[str, ...] = ()

    def to_json(self) -> dict:
        return {f.name: _plain(getattr(self, f.name)) for f in fields(self)
                if not (f.name in self._OMIT_NONE and getattr(self, f.name) is None)}


@dataclass(frozen=True, kw_only=True)
class VerificationSummary(_Json):
    """What `verify` found on the written files: failures by trajectory label."""

    passed: bool
    trajectories: int
    failures: dict[str, list[str]] = field(default_factory=dict)


@dataclass(frozen=True, kw_only=True)
class RunSettings(_Json):
    seed: int
    iterations: int
    jobs_independent: bool
    colony_size: int
    check_points: int
    restarts: int
    nelder_mead_evaluations: int
    densify_iterations: int


@dataclass(frozen=True, kw_only=True)
class MoveSummary(_Json):
    time_s: float
    feasible: bool
    outcome: str
    verified: bool
    evaluations: int
    iterations: int
    seed: list[int]
    manual_time_s: float | None
    manual_ok: bool | None     # the manual route clear, within the limits and the arm's; None: no manual route
    trajectory: str | None     # its file, relative to the results directory; None: no trajectory
    control_points: int        # the count of the reported path's level; 0: a fallback route, not a search result
    lower_bound_s: float       # the straight line's time: a proven lower bound
    route_estimate_s: float    # the shortest collision-free route found, timed as a straight move (an estimate)
    route_length_m: float
    gap_to_bound_pct: float
    gap_to_estimate_pct: float
    bend_cost_pct: float       # the time over a straight move as long as the path, slowed alike: what its bends cost
    arm: dict | None = None    # the arm's figures along the trajectory: peaks as % of limits, manipulability
    _OMIT_NONE = ("arm",)


@dataclass(frozen=True, kw_only=True)
class CellSummary(_Json):
    """`optimize`: one cell's summary.json."""

    cell: str
    cell_file: str | None      # the cell YAML (absolute): `verify` re-reads it when its hash matches
    cell_hash: str
    settings: RunSettings
    moves: dict[str, MoveSummary]
    sequences: dict[str, float]
    cycle_time_s: float
    manual_cycle_time_s: float
    reduction_vs_manual_pct: float
    paper_cycle_s: dict[str, float] | None  # None: the cell is not the paper's (output.paper.reproduces)
    all_feasible: bool
    verification: VerificationSummary
    versions: dict[str, str | None]
    arm: dict | None = None    # urdf, tool_frame, tool_offset_m, base_pose, joints (the joints files' columns)
    _OMIT_NONE = ("arm", "paper_cycle_s")

    @property
    def ok(self) -> bool:
        """Every move feasible and every written trajectory verified."""
        return self.all_feasible and self.verification.passed

    @property
    def manual_infeasible(self) -> list[str]:
        """The moves whose manual route collides, breaks a limit or the arm cannot follow."""
        return [name for name, m in self.moves.items() if m.manual_ok is False]

    def versus_manual(self) -> str:
        """The cycle against the manual one, in words; no percentage against manual routes that are infeasible."""
        bad = self.manual_infeasible
        if bad:
            return (f"{self.manual_cycle_time_s:.3f} s manual, not a comparison: the manual route of "
                    f"{', '.join(bad)} is not feasible")
        return f"{self.manual_cycle_time_s:.3f} s manual ({self.reduction_vs_manual_pct:.2f} % shorter)"


@dataclass(frozen=True, kw_only=True)
class CompareSummary(_Json):
    """`compare`: compare/summary.json."""

    cell: str
    cell_file: str | None
    cell_hash: str
    optimal_reused_from_cache: list[str]
    methods: list[str]
    sequences: dict[str, dict[str, float]]
    cycle_time_s: dict[str, float]
    reduction_pct: dict[str, float]
    paper: dict | None         # the paper's cycles and reductions; None: the cell is not the paper's
    all_feasible: dict[str, bool]
    verification: VerificationSummary
    rrt: dict | None
    table3: dict
    trajectories: list[str]    # the baselines' files, relative to the results directory
    _OMIT_NONE = ("paper",)

    @property
    def ok(self) -> bool:
        """The optimal moves all feasible and every trajectory verified (colliding manual routes excepted)."""
        return self.all_feasible["optimal"] and self.verification.passed


@dataclass(kw_only=True)
class ReportRow:
    """One row of Table 2's analogue: a method on a move. wall_s None: left out (--no-timing)."""

    move: str
    method: str
    time_s: float
    length_m: float
    smoothness_deg: float
    min_clearance_m: float
    evaluations: int
    wall_s: float | None
    outcome: str
    feasible: bool = False
    waypoint_length_m: float = float("nan")
    waypoint_smoothness_deg: float = float("nan")
    control_points: int | None = None
    lower_bound_s: float = float("nan")
    route_estimate_s: float = float("nan")
    gap_to_bound_pct: float = float("nan")
    gap_to_estimate_pct: float = float("nan")
    bend_cost_pct: float = float("nan")
    peak_joint_speed_pct: float = float("nan")
    peak_joint_acc_pct: float = float("nan")
    min_manipulability: float = float("nan")
    min_link_clearance_m: float = float("nan")

    def cell(self, column: str):
        return getattr(self, column)
