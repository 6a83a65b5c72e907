"""Compiled Eq. 1: the second-order Taylor step of the curve parameter per period."""
import math

import numpy as np
from numba import njit

from cobotplan.path._kernels import eval_ders_ws, workspace


@njit(cache=True)
def taylor_parameters(knots, order, ctrl, s):
    """u_k for the arc lengths s_k: u_{k+1} = u_k + ds/|C'| - (C'.C'') ds^2 / (2 |C'|^4)."""
    n = s.shape[0]
    u = np.empty(n)
    u[0] = 0.0
    buf = np.empty((3, ctrl.shape[1]))
    b = np.empty((3, order))
    ws = workspace(order)
    for k in range(n - 1):
        ds = s[k + 1] - s[k]
        eval_ders_ws(knots, order, ctrl, min(u[k], 1.0), 2, buf, b, ws)
        sq = buf[1, 0] ** 2 + buf[1, 1] ** 2 + buf[1, 2] ** 2
        dot = buf[1, 0] * buf[2, 0] + buf[1, 1] * buf[2, 1] + buf[1, 2] * buf[2, 2]
        speed = math.sqrt(sq)
        if speed <= 0.0:
            u[k + 1] = u[k]
            continue
        # not clamped at 1: the caller closes the drift, which may be either sign
        u[k + 1] = max(u[k] + ds / speed - dot / (2.0 * sq * sq) * ds * ds, u[k])
    return u
