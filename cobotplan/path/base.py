"""The path interface every consumer sees (after toppra's AbstractGeometricPath)."""
from typing import Protocol

import numpy as np


class GeometricPath(Protocol):
    """A geometric path C(u) in R^3, u in [0, 1]."""

    def evaluate(self, u, order: int = 0) -> np.ndarray:
        """The order-th derivative with respect to u, shape (len(u), 3) or (3,)."""
        ...

    @property
    def length(self) -> float:
        """Arc length [m]."""
        ...

    def parameter_at(self, s) -> np.ndarray:
        """u at arc length s [m]."""
        ...

    def curvature(self, u) -> np.ndarray:
        """[1/m]."""
        ...
