"""Compiled batch objective: time T(x) and violation V(x) for many candidates at once."""
import math
from collections import namedtuple

import numpy as np

from cobotplan._jit import njit
from cobotplan.geometry._sdf import violation
from cobotplan.path._kernels import eval_grid
from cobotplan.profile._core import profile_time
from cobotplan.profile.types import PlanStatus

BatchEvaluation = namedtuple("BatchEvaluation", ["times", "violations"])
UNTRUSTED_PROFILE_VIOLATION = 1e-9  # a profile the planner could not certify counts as (barely) infeasible
LIPSCHITZ_INFLATION = 0.505  # half the largest check-point gap, and 1 % more against rounding
ROUND_LIMIT = int(PlanStatus.ROUND_LIMIT)  # this status and above: the profile may exceed V_lim


@njit(cache=True)
def evaluate_batch(X, start, end, c_spans, c_basis, kinds, params, grid, margins, lipschitz,
                   knots, order, u_grid, g_spans, g_basis, gl_x, gl_w,
                   lim, cfg):
    n, d = X.shape
    n_ctrl = d // 3 + 2
    times = np.full(n, math.inf)
    viol = np.zeros(n)
    ctrl = np.empty((n_ctrl, 3))
    pts = np.empty((c_spans.shape[0], 1, 3))
    for r in range(n):
        ctrl[0] = start
        ctrl[n_ctrl - 1] = end
        for i in range(n_ctrl - 2):
            for k in range(3):
                ctrl[i + 1, k] = X[r, 3 * i + k]
        eval_grid(ctrl, c_spans, c_basis, pts)
        if lipschitz:
            # signed distances are 1-Lipschitz: every path point lies within half a check-point gap
            # of a check point, so inflating the margins by that much makes the check conservative
            gap = 0.0
            for i in range(pts.shape[0] - 1):
                dx = pts[i + 1, 0, 0] - pts[i, 0, 0]
                dy = pts[i + 1, 0, 1] - pts[i, 0, 1]
                dz = pts[i + 1, 0, 2] - pts[i, 0, 2]
                gap = max(gap, math.sqrt(dx * dx + dy * dy + dz * dz))
            v = violation(pts[:, 0, :], kinds, params, grid, margins + LIPSCHITZ_INFLATION * gap)
        else:
            v = violation(pts[:, 0, :], kinds, params, grid, margins)
        if v > 0.0:
            viol[r] = v
            continue
        timed = profile_time(knots, order, ctrl, u_grid, g_spans, g_basis, gl_x, gl_w, lim, cfg)
        if timed.status >= ROUND_LIMIT:
            viol[r] = UNTRUSTED_PROFILE_VIOLATION
        else:
            times[r] = timed.duration
    return BatchEvaluation(times, viol)
