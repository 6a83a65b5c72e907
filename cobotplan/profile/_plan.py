"""Compiled choice of plan: the faster of the critical-point plan and the grid plan.

Both are checked against the same conservative V_lim envelope; the
critical-point plan (the paper's) wins where jerk binds, the grid plan where
jerk is cheap and the profile should ride V_lim.
"""
from collections import namedtuple

import numpy as np

from cobotplan._jit import njit
from cobotplan.profile import _grid_plan as grid
from cobotplan.profile._planner import OK, plan_path, total_time

from cobotplan.profile.types import Segmentation

CRITICAL_POINTS, GRID = int(Segmentation.CRITICAL_POINTS), int(Segmentation.GRID)

# A planned profile: n nodes at arc lengths node_s with speeds node_v, and per segment its cap, plateau
# acceleration, peak speed and cruise time; the planner's status, its rounds, the plan kind, the duration.
PlannedProfile = namedtuple("PlannedProfile", ["n", "node_s", "node_v", "seg_cap", "seg_a", "seg_vp", "seg_tc",
                                               "status", "rounds", "kind", "duration"])
GridPlan = namedtuple("GridPlan", ["n", "node_s", "node_v", "seg_cap", "seg_a", "seg_vp", "seg_tc", "duration"])


@njit(cache=True)
def _grid_plan(knots, order, ctrl, lim, u, s, v, refine_rounds, refine_tol, max_sub, gentle):
    """The grid plan after refine_rounds rounds of subdividing the cells it rides."""
    v_max, a_max, j_max = lim[0], lim[1], lim[2]
    n = s.shape[0]
    for rnd in range(refine_rounds + 1):
        caps, node_v, seg_cap = np.empty(n), np.empty(n), np.empty(n)
        seg_a, seg_vp, seg_tc = np.empty(n), np.empty(n), np.empty(n)
        duration = grid.plan_cells(s, v, n, v_max, a_max, j_max, gentle, caps, node_v, seg_cap, seg_a,
                                   seg_vp, seg_tc)
        if rnd == refine_rounds:
            break
        sub = np.empty(n, dtype=np.int64)
        n_new = grid.subdivisions(v, caps, node_v, n, refine_tol, max_sub, sub)
        if n_new == n:
            break
        ru, rs, rv = np.empty(n_new), np.empty(n_new), np.empty(n_new)
        n = grid.refine(knots, order, ctrl, lim, u, s, v, n, sub, ru, rs, rv)
        u, s, v = ru, rs, rv
    return GridPlan(n, s, node_v, seg_cap, seg_a, seg_vp, seg_tc, duration)


@njit(cache=True)
def plan_profile(knots, order, ctrl, lim, u, s, v, crit_u, crit_s, crit_v, n_crit, cfg):
    """The faster plan, as a PlannedProfile. cfg: ProfilerSettings.kernel_tuple."""
    tol, max_rounds, max_nodes, k_samples, _, gate, refine_rounds, refine_tol, max_sub, gentle = cfg
    v_max, a_max, j_max = lim[0], lim[1], lim[2]
    # V_lim is monotone between consecutive merged samples: the envelope both plans are held under
    m = s.shape[0]
    mu, ms, mv = np.empty(m + n_crit), np.empty(m + n_crit), np.empty(m + n_crit)
    is_crit = np.zeros(m + n_crit, dtype=np.bool_)
    nm = grid.merge_critical(u, s, v, crit_u, crit_s, crit_v, n_crit, mu, ms, mv, is_crit)
    mu, ms, mv, is_crit = mu[:nm], ms[:nm], mv[:nm], is_crit[:nm]
    cp = plan_path(ms, mv, is_crit, crit_s, crit_v, n_crit, v_max, a_max, j_max, tol, max_rounds, max_nodes,
                   k_samples)
    duration = total_time(cp.node_v, cp.seg_vp, cp.seg_tc, cp.n, a_max, j_max)
    if grid.worth_trying(s[m - 1], m, v_max, a_max, j_max, gate):
        g = _grid_plan(knots, order, ctrl, lim, mu, ms, mv, refine_rounds, refine_tol, max_sub, gentle)
        if g.duration < duration:
            return PlannedProfile(g.n, g.node_s, g.node_v, g.seg_cap, g.seg_a, g.seg_vp, g.seg_tc, OK, 1, GRID,
                                  g.duration)
    return PlannedProfile(cp.n, cp.node_s, cp.node_v, cp.seg_cap, np.full(cp.n, a_max), cp.seg_vp, cp.seg_tc,
                          cp.status, cp.rounds, CRITICAL_POINTS, duration)
