"""Gauss-Legendre rules on [0, 1], for arc length: the package's one source of quadrature nodes."""
import math
from functools import lru_cache

import numpy as np

# The 3-point rule in closed form (exactly symmetric weights): the setpoint interpolator's rule over one
# period, compiled in as constants.
GL3_NODES = np.array([0.5 - math.sqrt(0.15), 0.5, 0.5 + math.sqrt(0.15)])
GL3_WEIGHTS = np.array([5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0])


@lru_cache(maxsize=None)
def gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """n-point nodes and weights on [0, 1] (numpy's leggauss, mapped), read-only."""
    x, w = np.polynomial.legendre.leggauss(n)
    x, w = np.ascontiguousarray(0.5 * (x + 1.0)), np.ascontiguousarray(0.5 * w)
    x.setflags(write=False)
    w.setflags(write=False)
    return x, w
