"""Compiled Eq. 1: the second-order Taylor step of the curve parameter per period,
with an arc-length corrector.

Eq. 1 alone drifts where the parameterisation is uneven (|C'| changing fast):
its local error reaches ~1 % of a step there, which shows as a speed above
v_max in the setpoints. After each Taylor step the arc length actually covered
is integrated (3-point Gauss-Legendre over the step) and one Newton step in u
removes the difference (more where |C'| almost vanishes, at a cusp), so each setpoint lies at its commanded s to ~1e-12.
"""
import math

import numpy as np

from cobotplan._jit import njit
from cobotplan.path._kernels import arc_length, eval_ders_ws, workspace
from cobotplan.path.quadrature import GL3_NODES, GL3_WEIGHTS

CORRECTOR_STEPS = 8


@njit(cache=True)
def taylor_parameters(knots, order, ctrl, s):
    """u_k for the arc lengths s_k: Taylor predictor u + ds/|C'| - (C'.C'') ds^2 / (2 |C'|^4), then a corrector."""
    n = s.shape[0]
    u = np.empty(n)
    u[0] = 0.0
    buf = np.empty((3, ctrl.shape[1]))
    b = np.empty((3, order))
    ws = workspace(order)
    covered = 0.0  # arc length at u[k]
    for k in range(n - 1):
        ds = s[k + 1] - covered  # aim at the commanded s, not at the previous step's target
        eval_ders_ws(knots, order, ctrl, min(u[k], 1.0), 2, buf, b, ws)
        sq = buf[1, 0] ** 2 + buf[1, 1] ** 2 + buf[1, 2] ** 2
        dot = buf[1, 0] * buf[2, 0] + buf[1, 1] * buf[2, 1] + buf[1, 2] * buf[2, 2]
        speed = math.sqrt(sq)
        curve = math.sqrt(buf[2, 0] ** 2 + buf[2, 1] ** 2 + buf[2, 2] ** 2)
        if ds <= 0.0 or (speed <= 0.0 and curve <= 0.0):
            u[k + 1] = u[k]
            continue
        if curve > 0.0 and (speed <= 0.0 or ds / speed > math.sqrt(2.0 * ds / curve)):
            # at a cusp (|C'| ~ 0) the curve leaves as |C''| u^2 / 2: the first-order step would overshoot
            un = min(u[k] + math.sqrt(2.0 * ds / curve), 1.0)
        else:
            un = min(max(u[k] + ds / speed - dot / (2.0 * sq * sq) * ds * ds, u[k]), 1.0)
        got = covered + arc_length(knots, order, ctrl, u[k], un, GL3_NODES, GL3_WEIGHTS, buf, b, ws)
        for _ in range(CORRECTOR_STEPS):  # one step suffices on smooth stretches; near a cusp it takes more
            eval_ders_ws(knots, order, ctrl, un, 1, buf, b, ws)
            sp = math.sqrt(buf[1, 0] ** 2 + buf[1, 1] ** 2 + buf[1, 2] ** 2)
            if sp <= 0.0:
                break
            corrected = min(max(un + (s[k + 1] - got) / sp, u[k]), 1.0)
            if corrected == un:
                break
            got = covered + arc_length(knots, order, ctrl, u[k], corrected, GL3_NODES, GL3_WEIGHTS, buf, b, ws)
            un = corrected
            if abs(s[k + 1] - got) <= 1e-15 * (1.0 + s[k + 1]):
                break
        u[k + 1] = un
        covered = got
    return u
