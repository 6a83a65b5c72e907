"""Optimiser results and Deb's rules."""
from dataclasses import dataclass, field
from enum import Enum

import numpy as np


class Status(Enum):
    FEASIBLE = "feasible"
    LOWER_BOUND = "feasible, at the proven lower bound"
    INFEASIBLE = "infeasible"


@dataclass
class OptimizeResult:
    """Like scipy's: x, fun, nfev, nit, status, message; plus the constraint violation."""

    x: np.ndarray
    fun: float
    violation: float
    nfev: int
    nit: int
    status: Status
    message: str
    history: list[tuple[int, float]] = field(default_factory=list)  # (nfev, best feasible fun)
    population: np.ndarray | None = None  # the final food sources, to warm-start a follow-up search

    @property
    def feasible(self) -> bool:
        return self.status is not Status.INFEASIBLE


def deb_better(f_a: float, v_a: float, f_b: float, v_b: float) -> bool:
    """Deb's rules: feasible beats infeasible; two infeasible, less violation; two feasible, lower objective."""
    if v_a == 0.0 and v_b == 0.0:
        return f_a < f_b
    if v_a == 0.0 or v_b == 0.0:
        return v_a == 0.0
    return v_a < v_b
