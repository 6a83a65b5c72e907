"""Typed codes and settings of the profiler. Plain Python, no numba: the kernels take their values from here."""
from dataclasses import dataclass, replace
from enum import IntEnum


class PlanStatus(IntEnum):
    OK = 0            # first plan already under V_lim everywhere
    CORRECTED = 1     # the dense check lowered the profile where it exceeded V_lim
    ROUND_LIMIT = 2   # corrections did not converge: may exceed V_lim
    NODE_LIMIT = 3    # too many nodes: may exceed V_lim

    @property
    def trusted(self) -> bool:
        return self in (PlanStatus.OK, PlanStatus.CORRECTED)


class Segmentation(IntEnum):
    CRITICAL_POINTS = 0  # the paper's: S-curves between critical points
    GRID = 1             # a node per sample: rides V_lim where jerk is cheap
    RIDE = 2             # rides V_lim with jerk-limited transitions (profile/ride.py)


class VLimitComponent(IntEnum):
    """The components of V_lim, in the order Eq. 3 lists them."""

    V_MAX = 0
    CHORD = 1
    CENTRIPETAL_ACC = 2
    CENTRIPETAL_JERK = 3


class Phase(IntEnum):
    """The seven phases of an S-curve segment: rise v0 -> vp, cruise at vp, fall vp -> v1."""

    RISE_JERK_UP = 0
    RISE_PLATEAU = 1
    RISE_JERK_DOWN = 2   # the rise's end: at the peak speed
    CRUISE = 3
    FALL_JERK_UP = 4     # the fall's start: still at the peak speed
    FALL_PLATEAU = 5
    FALL_JERK_DOWN = 6
    NONE = -1            # no phase (a segment that never exceeds its envelope)


class SegmentBinding(IntEnum):
    """The limit that shapes a segment (profile --json `binding`)."""

    V_MAX = 0   # cruises at v_max
    CAP = 1     # cruises at a V_lim cap below v_max
    A_MAX = 2   # its changes reach a_max
    J_MAX = 3   # too short for a plateau: jerk limits it

    @property
    def label(self) -> str:
        return self.name.lower()


@dataclass(frozen=True)
class ProfilerSettings:
    """Numerical settings of the profiler."""

    cells_per_span: int = 24        # coarse V_lim scan: grid cells per knot span
    min_cells: int = 120            # and at least this many cells over the whole path
    tolerance: float = 1e-6         # allowed relative excess of v over V_lim on the dense check
    max_rounds: int = 128           # correction rounds of the dense check (a safety net: most need < 20)
    max_nodes: int = 256            # nodes (ends, critical points and inserted ones)
    samples_per_phase: int = 6      # dense check: samples per S-curve phase (cruise: every grid sample)
    max_critical: int = 128         # critical points kept per path
    grid_gate: float = 0.25         # try the grid plan where a_max / j_max [s] is below this part of a cell's time
    refine_rounds: int = 2          # grid plan: rounds of splitting the cells it rides ...
    refine_tolerance: float = 2e-3  # ... where V_lim changes by more than this fraction across one ...
    max_subcells: int = 4           # ... into at most this many per round
    gentle_change: float = 0.02     # grid plan: a cell changing speed by at most this fraction spreads it over the cell
    ride_cells: int = 600           # ride plan: cells, about even in time (0: not tried; not in the search's hot path)
    ride_iterations: int = 12       # ride plan: linear programmes
    ride_slow_floor: float = 0.01   # ride plan: nodes spaced for at least this fraction of v_max

    @property
    def compiled_only(self) -> "ProfilerSettings":
        """These settings without the ride plan: the compiled plans, as the search's objective times paths."""
        return replace(self, ride_cells=0)

    @property
    def kernel_tuple(self) -> tuple:
        """The settings in the order the compiled profile_time takes them."""
        return (float(self.tolerance), int(self.max_rounds), int(self.max_nodes), int(self.samples_per_phase),
                int(self.max_critical), float(self.grid_gate), int(self.refine_rounds), float(self.refine_tolerance),
                int(self.max_subcells), float(self.gentle_change))
