"""What a run writes to summary.json, as named types. `to_json()` gives the file's content."""
from dataclasses import dataclass, field, fields
from enum import Enum

from pydantic import BaseModel, ConfigDict

from cobotplan.output.layout import Method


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
    moves: list[str] | None = None   # the moves asked for (--moves); None: every move of the cell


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
    arm: "ArmFigures | None" = None   # the arm's figures along the trajectory: peaks as % of limits, manipulability
    item: dict | None = None   # what the move carries: name, mass_kg, com_m (in the tool frame)
    slosh_deg: float | None = None   # the peak tilt of its liquid's surface along the trajectory (None: no liquid)
    trajectory_sha256: str | None = None   # of the trajectory file as written: verify holds the file to it
    joints_sha256: str | None = None       # ... and of its joints file
    _OMIT_NONE = ("arm", "item", "slosh_deg", "trajectory_sha256", "joints_sha256")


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
    table3: "Table3 | None"    # None: no move to show the shapes on
    trajectories: list[str]    # the baselines' files, relative to the results directory
    # those of baselines reported infeasible (a colliding manual route, a route the arm cannot follow):
    # their failing checks are the reason given, and `verify` takes them as reported, as compare does
    failed_baselines: list[str]
    table3_simulated: str | None = None   # Table 3 from the simulation (simulate.py), its file; None: not run
    _OMIT_NONE = ("paper",)

    @property
    def ok(self) -> bool:
        """The optimal moves all feasible and every trajectory verified (colliding manual routes excepted)."""
        return self.all_feasible[Method.OPTIMAL] and self.verification.passed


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
    peak_joint_torque_pct: float = float("nan")
    min_manipulability: float = float("nan")
    min_link_clearance_m: float = float("nan")
    min_self_clearance_m: float = float("nan")
    slosh_deg: float = float("nan")

    def cell(self, column: str):
        return getattr(self, column)


@dataclass(frozen=True, kw_only=True)
class ArmFigures(_Json):
    """The arm along a trajectory (summary.json's move `arm`, `profile --arm --json`'s `arm`)."""

    peak_joint_speed_pct: float        # largest joint speed, as % of its limit
    peak_joint_acc_pct: float
    peak_joint_torque_pct: float       # largest joint torque, as % of its limit (the item's weight included)
    min_manipulability: float
    min_link_clearance_m: float        # smallest link distance to a shape, less that shape's margin
    ok: bool
    failures: list[str]
    time_stretch: float = 1.0          # how much longer the route takes so that the arm follows it
    min_self_clearance_m: float = float("inf")   # smallest distance of two of the arm's own links, less the margin
    slowed_where_joints_bind: bool = False   # ... slowed only where the joints bind, else all along
    pose_jump_from_previous_rad: float | None = None   # the pose change at rest from the previous move's end
    pose_jump_joint: str | None = None
    _OMIT_NONE = ("pose_jump_from_previous_rad", "pose_jump_joint")


@dataclass(frozen=True, kw_only=True)
class CriticalPointSummary(_Json):
    s_m: float
    v_lim_m_s: float
    binding: str       # the V_lim component that sets it


@dataclass(frozen=True, kw_only=True)
class SegmentSummary(_Json):
    s_start_m: float
    s_end_m: float
    v_start_m_s: float
    v_peak_m_s: float
    v_end_m_s: float
    duration_s: float
    binding: str       # the limit that shapes it: v_max, cap, a_max or j_max


@dataclass(frozen=True, kw_only=True)
class ProfileSummary(_Json):
    """`profile --json`: one path's motion. The S-curve's plan fields are None for the other shapes."""

    shape: str
    duration_s: float
    length_m: float
    peak_v_m_s: float
    peak_a_m_s2: float
    peak_j_m_s3: float
    status: str
    segmentation: str
    feedrate_error: float
    stops_s_m: list[float]             # arc lengths [m] of the cusps where the motion stops
    critical_points: list[CriticalPointSummary]
    segments: list[SegmentSummary]
    verified: bool
    verification_failures: list[str]
    profile_duration_s: float | None = None
    correction_rounds: int | None = None
    limits: dict[str, float] | None = None          # the S-curve's limits
    limits_honoured: list[str] | None = None        # another shape's checks that bound it
    arm: ArmFigures | None = None                   # with --arm
    _OMIT_NONE = ("profile_duration_s", "correction_rounds", "limits", "limits_honoured", "arm")


@dataclass(frozen=True, kw_only=True)
class CheckedMove(_Json):
    """`check`: what one move faces before any search."""

    move: str
    sequence: str
    safety_area: str | None
    straight_length_m: float
    straight_blocked_by: list[str]
    waypoints: int
    manual_length_m: float
    manual_blocked_by: list[str]
    arm_start_pose_blocked: str | None = None     # why no route can start (None: a pose is clear)
    arm_start_pose_from_home: bool | None = None  # None: the cell has no arm

    def to_json(self) -> dict:
        data = super().to_json()
        if self.arm_start_pose_from_home is None:   # no arm: no arm keys
            del data["arm_start_pose_blocked"], data["arm_start_pose_from_home"]
        return data


@dataclass(frozen=True, kw_only=True)
class CheckedMesh(_Json):
    """A mesh shape as loaded: its triangles and the search's grid of it."""

    name: str
    file: str
    triangles: int
    bounds_m: list[list[float]]      # lowest and highest corner, in the cell [m]
    watertight: bool
    open_edges: int
    grid_nodes: list[int]            # per axis
    grid_spacing_m: float
    grid_bound_m: float              # the most a grid read lies below the exact distance [m]
    grid_build_s: float
    grid_cached: bool                # read from the cache, not built by this run


@dataclass(frozen=True, kw_only=True)
class CellCheck(_Json):
    cell: str
    cell_hash: str
    moves: list[CheckedMove]
    meshes: list[CheckedMesh] = field(default_factory=list)

    @property
    def has_arm(self) -> bool:
        return any(m.arm_start_pose_from_home is not None for m in self.moves)


@dataclass(frozen=True, kw_only=True)
class ShapeIndicators(_Json):
    """Table 3's indicators of one profile shape on a move, from its setpoints (profile.shapes.motion_indicators)."""

    duration_s: float
    max_vel_mm_s: float
    S_vel_mm_s: float        # smoothness: RMS of the change between consecutive samples
    max_acc_mm_s2: float
    S_acc_mm_s2: float
    max_jerk_mm_s3: float
    S_jerk_mm_s3: float

    def of(self, indicator: str, quantity: str) -> float:
        """indicator max or S, quantity vel_mm_s, acc_mm_s2 or jerk_mm_s3."""
        return getattr(self, f"{indicator}_{quantity}")


@dataclass(frozen=True, kw_only=True)
class Table3(_Json):
    """`compare`'s Table 3 analogue: the three profile shapes on one move's optimal path."""

    move: str
    shapes: dict[str, ShapeIndicators]   # by ProfileShape value


# Read back: a summary.json on disk is untrusted input (a results folder may come from someone else, or be
# edited): the fields that verify and animate rely on are checked by type, the rest is ignored.
class _ReadBack(BaseModel):
    model_config = ConfigDict(extra="ignore", strict=True)


class WrittenArm(_ReadBack):
    pose_jump_from_previous_rad: float | None = None


class WrittenMove(_ReadBack):
    trajectory: str | None = None
    outcome: str | None = None
    time_s: float | None = None
    trajectory_sha256: str | None = None
    joints_sha256: str | None = None
    arm: WrittenArm | None = None


class WrittenSettings(_ReadBack):
    moves: list[str] | None = None


class WrittenSummary(_ReadBack):
    """summary.json (and compare/summary.json) as verify and animate read it back."""

    cell_hash: str
    cell_file: str | None = None
    settings: WrittenSettings | None = None
    moves: dict[str, WrittenMove] = {}
    trajectories: list[str] = []   # compare's: the baselines' files
    failed_baselines: list[str] = []   # compare's: those of baselines it reports infeasible

    @property
    def listed(self) -> set[str]:
        """The trajectory files the summary says the run wrote (relative paths)."""
        return {m.trajectory for m in self.moves.values() if m.trajectory} | set(self.trajectories)
