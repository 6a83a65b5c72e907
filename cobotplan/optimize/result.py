"""Optimiser results (Deb's rules are compiled, in _abc_kernels, and re-exported here)."""
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from cobotplan.optimize._abc_kernels import deb_better

__all__ = ["OptimizeResult", "Status", "deb_best_index", "deb_better"]


class Status(Enum):
    FEASIBLE = "feasible"
    LOWER_BOUND = "feasible, at the proven lower bound"
    STALLED = "feasible, no longer improving"
    AUDIT_FAILED = "feasible, stopped where the best failed the audit"
    INFEASIBLE = "infeasible"


@dataclass(frozen=True)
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



def deb_best_index(f: np.ndarray, v: np.ndarray) -> int:
    """The Deb-best of a batch (the first, on a tie)."""
    best = 0
    for i in range(1, f.size):
        if deb_better(f[i], v[i], f[best], v[best]):
            best = i
    return best
