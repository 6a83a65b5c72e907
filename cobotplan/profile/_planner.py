"""Compiled whole-path planner: S-curve segments between critical points.

Nodes are the path's ends (v = 0) and its critical points (v = V_lim). Forward
and backward passes lower node velocities until every segment is feasible.
Then each segment's profile is checked against a conservative envelope of V_lim
(the samples with the critical points merged in: see _vlim_bound) and corrected
where it would exceed it:
  - a violation close to a node lowers that node's velocity;
  - a violation at a segment's peak, where V_lim there is still above both ends and
    stays flat over the segment, lowers the segment's velocity cap (arcs of constant
    curvature);
  - any other violation splits the segment with a new node at V_lim.
Every correction only lowers velocities, so the loop converges; the round limit
is a safety net reported through the status code.
"""
from collections import namedtuple

import numpy as np

from cobotplan._jit import njit
from cobotplan.profile._scurve import (
    INFEASIBLE,
    integrate,
    plan_segment,
    segment_duration,
    segment_phases,
    velocity_passes,
)

from cobotplan.profile.types import Phase, PlanStatus

OK, CORRECTED = int(PlanStatus.OK), int(PlanStatus.CORRECTED)
ROUND_LIMIT, NODE_LIMIT = int(PlanStatus.ROUND_LIMIT), int(PlanStatus.NODE_LIMIT)
RISE_JERK_DOWN, CRUISE, FALL_JERK_UP = int(Phase.RISE_JERK_DOWN), int(Phase.CRUISE), int(Phase.FALL_JERK_UP)
NO_PHASE = int(Phase.NONE)

CUSP = 1e-3             # a critical point this far below its neighbours is a stop, not a bowl
FLAT = 1.02             # V_lim within this factor of a level over a segment: "flat", a cap fixes it
NEAR_NODE_CELLS = 0.25  # a violation within this many mean grid cells of a node lowers the node; farther, split
AT_REST = 1e-9          # a node slower than this fraction of v_max is at rest: it cannot be lowered
MIN_NODE_GAP = 1e-9     # critical points closer than this fraction of the length to a node are not nodes

SegmentCheck = namedtuple("SegmentCheck", ["ratio", "s", "v", "vlim", "phase"])  # the worst v / V_lim and where
PathPlan = namedtuple("PathPlan", ["n", "node_s", "node_v", "seg_cap", "seg_vp", "seg_tc", "status", "rounds"])


@njit(cache=True)
def _vlim_bound(s, s_grid, v_grid, is_crit):
    """V_lim near s. V_lim is monotone between samples: the lower sample bounds it, except next to
    a critical point (a minimum), where that bound would flatten the whole cell to the minimum:
    there the parabola with its vertex at the minimum (exact to second order). A minimum near
    zero is a cusp, not a parabola (V_lim rises like a root): the profile stops there anyway."""
    m = s_grid.shape[0]
    k = np.searchsorted(s_grid, s)
    if k <= 0:
        return v_grid[0]
    if k >= m:
        return v_grid[m - 1]
    c, o = (k - 1, k) if is_crit[k - 1] else (k, k - 1)
    if is_crit[c] and not is_crit[o]:
        if v_grid[c] <= CUSP * v_grid[o]:
            return v_grid[o]
        x = (s - s_grid[c]) / (s_grid[o] - s_grid[c])
        return v_grid[c] + (v_grid[o] - v_grid[c]) * x * x
    return min(v_grid[k], v_grid[k - 1])


@njit(cache=True)
def _flat(s_grid, v_grid, s_a, s_b, level):
    """Does V_lim stay within 2 % of level over [s_a, s_b]? Then a cap is the right fix (an arc of
    constant curvature); where it rises again, a new node lets the profile rise with it."""
    k0 = np.searchsorted(s_grid, s_a)
    k1 = np.searchsorted(s_grid, s_b)
    for k in range(k0, min(k1, s_grid.shape[0])):
        if v_grid[k] > FLAT * level:
            return False
    return True


@njit(cache=True)
def _plan_segments(node_s, node_v, cap, n, v_max, a_max, j_max, seg_vp, seg_tc, dirty, before):
    """Passes, then re-plan the segments whose ends or cap changed (marked dirty)."""
    before[:n] = node_v[:n]
    velocity_passes(node_s, node_v, cap, n, v_max, a_max, j_max)
    for i in range(n):
        if node_v[i] != before[i]:
            if i > 0:
                dirty[i - 1] = True
            if i < n - 1:
                dirty[i] = True
    for i in range(n - 1):
        if not dirty[i]:
            continue
        vp, tc = plan_segment(node_v[i], node_v[i + 1], node_s[i + 1] - node_s[i], min(v_max, cap[i]), a_max, j_max)
        if vp == INFEASIBLE:  # rounding at the feasibility edge: the passes made it feasible
            vp, tc = max(node_v[i], node_v[i + 1]), 0.0
        seg_vp[i] = vp
        seg_tc[i] = tc


@njit(cache=True)
def _check_segment(s_a, v_a, vp, v_b, tc, a_max, j_max, s_grid, v_grid, is_crit, k_samples, dur, jerk):
    """The worst ratio v / V_lim over the segment, with where it occurs (a SegmentCheck)."""
    segment_phases(v_a, vp, v_b, tc, a_max, j_max, dur, jerk)
    h_mean = s_grid[s_grid.shape[0] - 1] / max(s_grid.shape[0] - 1, 1)
    s, v, a = s_a, v_a, 0.0
    worst, ws, wv, ww, wp = 0.0, s_a, v_a, 1.0, NO_PHASE
    for p in range(7):
        T = dur[p]
        if T <= 0.0:
            continue
        jp = jerk[p]
        if p == CRUISE:
            # every grid sample inside it
            s_end = s + v * T
            k0 = np.searchsorted(s_grid, s)
            k1 = np.searchsorted(s_grid, s_end)
            for k in range(k0, min(k1, s_grid.shape[0])):
                w = v_grid[k]
                r = v / w if w > 0.0 else (np.inf if v > 0.0 else 0.0)
                if r > worst:
                    worst, ws, wv, ww, wp = r, s_grid[k], v, w, p
            s = s_end
            continue
        end = integrate(s, v, a, jp, T)
        # v is monotone within a phase and no sample around it is below its higher end: it cannot exceed
        # the envelope (each sample bounds its cells from below). Most phases stop here.
        k0 = max(np.searchsorted(s_grid, s) - 1, 0)
        k1 = min(np.searchsorted(s_grid, end.s), s_grid.shape[0] - 1)
        if max(v, end.v) <= v_grid[k0:k1 + 1].min():
            n_q = 0
        else:
            # about two samples per mean grid cell the phase crosses: long phases (low jerk) span many.
            # (Counting the cells themselves would flip with rounding where a phase starts on a sample.)
            n_q = max(k_samples, int(2.0 * (end.s - s) / h_mean) + 2)
        for q in range(1, n_q + 1):
            at = integrate(s, v, a, jp, T * q / n_q)
            w = _vlim_bound(at.s, s_grid, v_grid, is_crit)
            r = at.v / w if w > 0.0 else (np.inf if at.v > 0.0 else 0.0)
            if r > worst:
                worst, ws, wv, ww, wp = r, at.s, at.v, w, p
        s, v, a = end
    return SegmentCheck(worst, ws, wv, ww, wp)


@njit(cache=True)
def _initial_nodes(crit_s, crit_v, n_crit, length, v_max, node_s, node_v):
    """The path's ends at rest and its critical points at V_lim; returns the node count."""
    max_nodes = node_s.shape[0]
    node_s[0] = 0.0
    node_v[0] = 0.0
    n = 1
    min_gap = MIN_NODE_GAP * max(length, 1e-12)
    for c in range(n_crit):
        if crit_s[c] - node_s[n - 1] > min_gap and length - crit_s[c] > min_gap and n < max_nodes - 1:
            node_s[n] = crit_s[c]
            node_v[n] = min(crit_v[c], v_max)
            n += 1
    node_s[n] = length
    node_v[n] = 0.0
    return n + 1


@njit(cache=True)
def _shift_right(a, first, n):
    """a[first + 1 : n + 1] = a[first : n], making room at first."""
    for k in range(n, first, -1):
        a[k] = a[k - 1]


@njit(cache=True)
def _insert_node(i, s, v, n, node_s, node_v, cap, lowered, dirty, seg_vp, seg_tc):
    """A new node at (s, v) inside segment i, which it splits; returns the new count."""
    for a in (node_s, node_v, cap, lowered, seg_vp, seg_tc):
        _shift_right(a, i + 1, n)
    _shift_right(dirty, i + 1, n)
    node_s[i + 1] = s
    node_v[i + 1] = v
    lowered[i + 1] = 0.0
    cap[i + 1] = cap[i]
    dirty[i] = dirty[i + 1] = True
    return n + 1


@njit(cache=True)
def _lower_node(k, scale, node_v, lowered, dirty):
    """Node k lowered by scale, more each time it is lowered again (so repeated lowering converges)."""
    lowered[k] += 1.0
    node_v[k] *= scale ** lowered[k]
    dirty[k - 1] = dirty[k] = True


@njit(cache=True)
def plan_path(s_grid, vlim_grid, is_crit, crit_s, crit_v, n_crit, v_max, a_max, j_max,
              tol, max_rounds, max_nodes, k_samples):
    """S-curve segments between the ends and the critical points, corrected until under V_lim (a PathPlan).

    Each round plans the segments marked dirty, checks them, and fixes each violation one way:
    lower the nearer node, cap the segment (V_lim flat around its peak), or split it with a node."""
    length = s_grid[s_grid.shape[0] - 1]
    node_s = np.empty(max_nodes)
    node_v = np.empty(max_nodes)
    cap = np.full(max_nodes, v_max)
    lowered = np.zeros(max_nodes)  # times each node was lowered: repeated lowering grows geometrically
    seg_vp = np.zeros(max_nodes)
    seg_tc = np.zeros(max_nodes)
    dirty = np.ones(max_nodes, dtype=np.bool_)  # segments to (re)plan and (re)check; clean ones passed
    before = np.empty(max_nodes)
    check = np.zeros(max_nodes, dtype=np.bool_)
    n = _initial_nodes(crit_s, crit_v, n_crit, length, v_max, node_s, node_v)
    near = NEAR_NODE_CELLS * length / max(s_grid.shape[0] - 1, 1)
    dur = np.empty(7)
    jerk = np.empty(7)
    status = ROUND_LIMIT
    rounds = 0
    for rnd in range(max_rounds):
        rounds = rnd + 1
        _plan_segments(node_s, node_v, cap, n, v_max, a_max, j_max, seg_vp, seg_tc, dirty, before)
        violated = False
        full = False
        # this round checks the segments planned anew; corrections mark segments for the next round
        check[:n] = dirty[:n]
        dirty[:n] = False
        for i in range(n - 2, -1, -1):
            if not check[i]:
                continue
            w = _check_segment(node_s[i], node_v[i], seg_vp[i], node_v[i + 1], seg_tc[i],
                               a_max, j_max, s_grid, vlim_grid, is_crit, k_samples, dur, jerk)
            if w.ratio <= 1.0 + tol:
                continue
            violated = True
            scale = w.vlim / w.v if w.v > 0.0 else 0.0
            # a node already at rest cannot be lowered: split instead
            near_a = w.s - node_s[i] < near and i > 0 and node_v[i] > AT_REST * v_max
            near_b = node_s[i + 1] - w.s < near and i + 1 < n - 1 and node_v[i + 1] > AT_REST * v_max
            at_peak = RISE_JERK_DOWN <= w.phase <= FALL_JERK_UP
            if near_a and (not near_b or w.s - node_s[i] <= node_s[i + 1] - w.s):
                _lower_node(i, scale, node_v, lowered, dirty)
            elif near_b:
                _lower_node(i + 1, scale, node_v, lowered, dirty)
            elif at_peak and w.vlim >= max(node_v[i], node_v[i + 1]) and \
                    _flat(s_grid, vlim_grid, node_s[i], node_s[i + 1], w.vlim):
                cap[i] = w.vlim
                dirty[i] = True
            elif n < max_nodes:
                n = _insert_node(i, w.s, min(w.vlim, v_max), n, node_s, node_v, cap, lowered, dirty, seg_vp, seg_tc)
            else:
                full = True
        if not violated:
            status = OK if rnd == 0 else CORRECTED
            break
        if full:
            status = NODE_LIMIT
            break
    if status >= ROUND_LIMIT:
        # report the profile after the last corrections
        _plan_segments(node_s, node_v, cap, n, v_max, a_max, j_max, seg_vp, seg_tc, dirty, before)
    return PathPlan(n, node_s, node_v, cap, seg_vp, seg_tc, status, rounds)


@njit(cache=True)
def total_time(node_v, seg_vp, seg_tc, n, a_max, j_max):
    t = 0.0
    for i in range(n - 1):
        t += segment_duration(node_v[i], seg_vp[i], node_v[i + 1], seg_tc[i], a_max, j_max)
    return t
