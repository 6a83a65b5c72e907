"""What an optimiser sees of a problem: bounds and a batch evaluation (objective and violation)."""
from dataclasses import dataclass
from typing import Protocol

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
