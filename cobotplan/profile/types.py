"""Typed codes and settings of the profiler."""
from dataclasses import dataclass
from enum import IntEnum

from cobotplan.profile import _plan, _planner, _vlimit


class PlanStatus(IntEnum):
    OK = _planner.OK                    # first plan already under V_lim everywhere
    CORRECTED = _planner.CORRECTED      # the dense check lowered the profile where it exceeded V_lim
    ROUND_LIMIT = _planner.ROUND_LIMIT  # corrections did not converge: may exceed V_lim
    NODE_LIMIT = _planner.NODE_LIMIT    # too many nodes: may exceed V_lim

    @property
    def trusted(self) -> bool:
        return self in (PlanStatus.OK, PlanStatus.CORRECTED)


class Segmentation(IntEnum):
    CRITICAL_POINTS = _plan.CRITICAL_POINTS  # the paper's: S-curves between critical points
    GRID = _plan.GRID                        # a node per sample: rides V_lim where jerk is cheap


class VLimitComponent(IntEnum):
    V_MAX = _vlimit.V_MAX
    CHORD = _vlimit.CHORD
    CENTRIPETAL_ACC = _vlimit.CENTRIPETAL_ACC
    CENTRIPETAL_JERK = _vlimit.CENTRIPETAL_JERK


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

    @property
    def kernel_tuple(self) -> tuple:
        """The settings in the order the compiled profile_time takes them."""
        return (float(self.tolerance), int(self.max_rounds), int(self.max_nodes), int(self.samples_per_phase),
                int(self.max_critical), float(self.grid_gate), int(self.refine_rounds), float(self.refine_tolerance),
                int(self.max_subcells), float(self.gentle_change))
