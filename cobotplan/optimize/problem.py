"""What an optimiser sees of a problem: bounds and a batch evaluation (objective and violation)."""
from dataclasses import dataclass
from typing import Callable, Protocol

import numpy as np


@dataclass(frozen=True)
class Evaluation:
    times: np.ndarray       # the objective, T(x) [s]; inf where infeasible
    violations: np.ndarray  # V(x) >= 0; 0 iff feasible


class Problem(Protocol):
    """minimise the objective subject to violation = 0, lower <= x <= upper."""

    dim: int
    lower: np.ndarray
    upper: np.ndarray

    def evaluate(self, X: np.ndarray) -> Evaluation: ...


@dataclass(frozen=True)
class Audit:
    """A finer check of a point than the batch evaluation makes (for a move: its clearance between the
    check points). A search runs it on its best every `every` cycles; where the best fails it, the
    search stops and returns the last best that passed: past that point it exploits the evaluation's
    blind spots rather than improving."""

    passes: Callable[[np.ndarray], bool]
    every: int = 250
