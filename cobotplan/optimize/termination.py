"""When the search stops: a budget of cycles, or a proven lower bound reached."""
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

    def reached_target(self, fun: float, feasible: bool) -> bool:
        return feasible and fun <= self.target

    def done(self, nit: int, fun: float, feasible: bool) -> bool:
        return nit >= self.max_iterations or self.reached_target(fun, feasible)
