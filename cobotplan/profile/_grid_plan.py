"""Compiled grid plan: a node at every sample, one velocity change per cell.

The critical-point plan (_planner) has segments that accelerate at a_max and
nodes at zero acceleration between critical points, so it cannot ride a V_lim
that keeps rising or falling: where jerk is cheap it steps under it. The grid
plan puts a node at every sample (critical points included, so that V_lim is
monotone in each cell) and crosses each cell with one S-curve change between
its node velocities: the change at once, then cruise at the higher end (or
cruise first, when slowing down). Forward and backward passes in the
jerk-limited reachable velocity make it the time-optimal parameterization of
the sampled V_lim as j_max grows. Cells it rides (a node at its cap) are split
first, in rounds, where V_lim changes by more than a set fraction across them:
the samples' conservative envelope then hugs V_lim.

Each change stays between its node velocities, and each node is capped by
V_lim at its own and its neighbouring samples, so the plan stays under V_lim
at every sample of the refined grid and, V_lim being monotone per cell, between.
"""
import math

import numpy as np

from cobotplan._jit import njit
from cobotplan.path._kernels import workspace
from cobotplan.profile._sampling import hermite_length, speed_and_vlim
from cobotplan.profile._scurve import (
    INFEASIBLE,
    gentlest_acceleration,
    plan_segment,
    segment_duration,
    velocity_passes,
)


@njit(cache=True)
def worth_trying(length, m, v_max, a_max, j_max, gate):
    """A node per cell costs a jerk-up and a jerk-down per cell: only worth it where those
    take a small part (gate) of the time to cross a mean cell at v_max."""
    return a_max / j_max <= gate * length / max(m - 1, 1) / v_max


@njit(cache=True)
def merge_critical(u, s, v, crit_u, crit_s, crit_v, n_crit, out_u, out_s, out_v, is_crit):
    """Samples and critical points in one increasing sequence (is_crit marks the latter);
    returns its length."""
    m = s.shape[0]
    min_gap = 1e-12 * max(s[m - 1], 1e-300)
    n = 0
    c = 0
    for k in range(m):
        while c < n_crit and crit_s[c] < s[k]:
            if crit_s[c] - out_s[n - 1] > min_gap and s[k] - crit_s[c] > min_gap:
                out_u[n], out_s[n], out_v[n], is_crit[n] = crit_u[c], crit_s[c], crit_v[c], True
                n += 1
            c += 1
        out_u[n], out_s[n], out_v[n], is_crit[n] = u[k], s[k], v[k], False
        n += 1
    return n


@njit(cache=True)
def node_caps(v, n, v_max, caps):
    caps[0] = 0.0
    caps[n - 1] = 0.0
    for k in range(1, n - 1):
        caps[k] = min(v_max, min(v[k], min(v[k - 1], v[k + 1])))


@njit(cache=True)
def subdivisions(v, caps, node_v, n, tol, max_sub, sub):
    """Sub-cells per cell: more where a node rides its cap and V_lim changes across the cell."""
    total = 0
    for k in range(n - 1):
        r = 1
        riding = node_v[k] >= caps[k] * (1.0 - 1e-12) or node_v[k + 1] >= caps[k + 1] * (1.0 - 1e-12)
        lo = min(v[k], v[k + 1])
        if riding and lo > 0.0:
            r = min(max_sub, int(math.ceil(abs(v[k + 1] - v[k]) / (tol * lo))))
            r = max(r, 1)
        sub[k] = r
        total += r
    return total + 1


@njit(cache=True)
def refine(knots, order, ctrl, lim, u, s, v, n, sub, out_u, out_s, out_v):
    """Samples with each cell k split into sub[k] equal steps in u; returns the new count.
    Arc length from the cell's start by the Hermite rule: one path evaluation per new sample."""
    buf, b, ws = np.empty((3, 3)), np.empty((3, order)), workspace(order)
    q_out = 0
    for k in range(n - 1):
        out_u[q_out], out_s[q_out], out_v[q_out] = u[k], s[k], v[k]
        q_out += 1
        r = sub[k]
        if r <= 1:
            continue
        h = (u[k + 1] - u[k]) / r
        sp0, dsp0, _ = speed_and_vlim(knots, order, ctrl, u[k], lim, buf, b, ws)
        s_q = s[k]
        for q in range(1, r):
            uq = u[k] + (u[k + 1] - u[k]) * q / r
            sp1, dsp1, vq = speed_and_vlim(knots, order, ctrl, uq, lim, buf, b, ws)
            s_q += hermite_length(h, sp0, dsp0, sp1, dsp1)
            out_u[q_out], out_s[q_out], out_v[q_out] = uq, s_q, vq
            sp0, dsp0 = sp1, dsp1
            q_out += 1
    out_u[q_out], out_s[q_out], out_v[q_out] = u[n - 1], s[n - 1], v[n - 1]
    return q_out + 1


@njit(cache=True)
def plan_cells(s, v, n, v_max, a_max, j_max, gentle, caps, node_v, seg_cap, seg_a, seg_vp, seg_tc):
    """Fills node caps and velocities and one change per cell on these samples; returns the
    duration (inf if the path cannot be crossed: a zero cap on both ends of a cell). A cell's
    cap is its higher node velocity where that node rides V_lim, else v_max.

    A small change (at most the fraction gentle of the speed) is spread over its whole cell at
    the gentlest acceleration: where the plan rides V_lim, consecutive cells then share one
    smooth acceleration instead of switching between 0 and a_max in every cell."""
    node_caps(v, n, v_max, caps)
    node_v[:n] = caps[:n]
    seg_cap[:n] = v_max  # no segment caps in the passes; each cell's is set below
    velocity_passes(s, node_v, seg_cap, n, v_max, a_max, j_max)
    t = 0.0
    for k in range(n - 1):
        v0, v1, h = node_v[k], node_v[k + 1], s[k + 1] - s[k]
        if v0 + v1 <= 0.0:
            if h > 0.0:
                return math.inf
            seg_cap[k], seg_a[k], seg_vp[k], seg_tc[k] = v_max, a_max, 0.0, 0.0
            continue
        seg_vp[k] = max(v0, v1)
        if abs(v1 - v0) <= gentle * seg_vp[k]:
            seg_a[k] = gentlest_acceleration(v0, v1, h, a_max, j_max)
            seg_tc[k] = h / v0 if v0 == v1 else 0.0
        else:
            # the change at full acceleration, then cruise at the higher end (or cruise, then the change)
            vp, tc = plan_segment(v0, v1, h, seg_vp[k], a_max, j_max)
            seg_a[k], seg_tc[k] = a_max, tc if vp != INFEASIBLE else 0.0
        high = k if v0 >= v1 else k + 1
        seg_cap[k] = seg_vp[k] if node_v[high] >= caps[high] * (1.0 - 1e-12) else v_max
        t += segment_duration(v0, seg_vp[k], v1, seg_tc[k], seg_a[k], j_max)
    return t
