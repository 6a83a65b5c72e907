"""Compiled path -> time: sampling, critical points and planning in one call (the hot path)."""
import numpy as np
from numba import njit

from cobotplan.profile._planner import plan_path, total_time
from cobotplan.profile._sampling import sample_path


@njit(cache=True)
def profile_time(knots, order, ctrl, u_grid, g_spans, g_basis, gl_x, gl_w,
                 lim, tol, max_rounds, max_nodes, k_samples, max_crit):
    """(duration [s], PlanStatus code, path length [m]) of the planned profile."""
    m = u_grid.shape[0]
    s = np.empty(m)
    kappa = np.empty(m)
    vl = np.empty(m)
    cu = np.empty(max_crit)
    cs = np.empty(max_crit)
    cv = np.empty(max_crit)
    n_crit = sample_path(knots, order, ctrl, u_grid, g_spans, g_basis, gl_x, gl_w,
                         lim, s, kappa, vl, cu, cs, cv)
    n, node_s, node_v, cap, vp, tc, status, rounds = plan_path(
        s, vl, cs, cv, n_crit, lim[0], lim[1], lim[2], tol, max_rounds, max_nodes, k_samples)
    return total_time(node_v, vp, tc, n, lim[1], lim[2]), status, s[m - 1]
