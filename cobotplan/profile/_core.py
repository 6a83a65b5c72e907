"""Compiled path -> time: sampling, critical points and planning in one call (the hot path)."""
from collections import namedtuple

import numpy as np

from cobotplan._jit import njit
from cobotplan.profile._plan import plan_profile
from cobotplan.profile._sampling import sample_path

ProfileTime = namedtuple("ProfileTime", ["duration", "status", "length"])  # [s], PlanStatus code, [m]


@njit(cache=True)
def profile_time(knots, order, ctrl, u_grid, g_spans, g_basis, gl_x, gl_w,
                 lim, cfg):
    """The planned profile's ProfileTime. cfg: ProfilerSettings.kernel_tuple."""
    max_crit = cfg[4]
    m = u_grid.shape[0]
    s = np.empty(m)
    kappa = np.empty(m)
    vl = np.empty(m)
    cu = np.empty(max_crit)
    cs = np.empty(max_crit)
    cv = np.empty(max_crit)
    n_crit = sample_path(knots, order, ctrl, u_grid, g_spans, g_basis, gl_x, gl_w,
                         lim, s, kappa, vl, cu, cs, cv)
    out = plan_profile(knots, order, ctrl, lim, u_grid, s, vl, cu, cs, cv, n_crit, cfg)
    return ProfileTime(out.duration, out.status, s[m - 1])
