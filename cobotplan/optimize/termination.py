"""When the search stops: a budget of cycles, a proven lower bound reached, or a feasible best that
stopped improving."""
import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Termination:
    """Stop after max_iterations cycles, or as soon as a feasible best reaches target.

    target is a lower bound on the objective (for a move: the straight line's
    time, which no other path can beat), so reaching it means the optimum.
    """

    max_iterations: int
    target: float = -math.inf
    stall_iterations: int | None = None  # stop when a feasible best has not improved for this many cycles ...
    stall_rtol: float = 1e-4             # ... by more than this fraction

    def reached_target(self, fun: float, feasible: bool) -> bool:
        return feasible and fun <= self.target

    def stalled(self, nit: int, last_improved: int, feasible: bool) -> bool:
        return feasible and self.stall_iterations is not None and nit - last_improved >= self.stall_iterations

    def done(self, nit: int, fun: float, feasible: bool, last_improved: int = 0) -> bool:
        return nit >= self.max_iterations or self.reached_target(fun, feasible) or \
            self.stalled(nit, last_improved, feasible)
