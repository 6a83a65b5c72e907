"""Compiled path sampling: arc length, curvature and V_lim on a fixed u-grid, and
curvature-critical points (coarse scan, then Brent refinement to the local minimum).

The grid's basis functions are precomputed once per knot vector (PathGrid), so
that one evaluation costs a few small dot products per sample.
"""
import math

import numpy as np

from cobotplan._jit import njit
from cobotplan.path._kernels import arc_length, eval_ders_ws, eval_grid, workspace
from cobotplan.profile._vlimit import curvature, free_curvature, vlim

_GOLD = 0.3819660112501051


@njit(cache=True)
def speed_cap(u, lim):
    """The extra speed cap at u that lim may carry after its five limits (profile.limits.SpeedCaps:
    the count, then the parameters, then the caps [m/s]; linear between them); inf when it carries none."""
    if lim.shape[0] <= 5:
        return math.inf
    n = int(lim[5])
    return np.interp(u, lim[6:6 + n], lim[6 + n:6 + 2 * n])


@njit(cache=True)
def _vlim_at(knots, order, ctrl, u, lim, buf, b, ws):
    eval_ders_ws(knots, order, ctrl, u, 2, buf, b, ws)
    k = curvature(buf[1, 0], buf[1, 1], buf[1, 2], buf[2, 0], buf[2, 1], buf[2, 2])
    return min(vlim(k, lim[0], lim[1], lim[2], lim[3], lim[4]), speed_cap(u, lim))


@njit(cache=True)
def _speed_terms(d):
    """(|C'|, d|C'|/du) from rows C, C', C'' at one parameter."""
    d1, d2 = d[1], d[2]
    speed = math.sqrt(d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2])
    dspeed = (d1[0] * d2[0] + d1[1] * d2[1] + d1[2] * d2[2]) / speed if speed > 0.0 else 0.0
    return speed, dspeed


@njit(cache=True)
def speed_and_vlim(knots, order, ctrl, u, lim, buf, b, ws):
    """(|C'|, d|C'|/du, V_lim) at one parameter: what the Hermite arc-length rule and the envelope need."""
    v = _vlim_at(knots, order, ctrl, u, lim, buf, b, ws)
    speed, dspeed = _speed_terms(buf)
    return speed, dspeed, v


@njit(cache=True)
def hermite_length(h, speed0, dspeed0, speed1, dspeed1):
    """Arc length over a step h in u: the trapezoid on |C'| corrected by its derivative (4th order)."""
    return 0.5 * h * (speed0 + speed1) + h * h / 12.0 * (dspeed0 - dspeed1)


@njit(cache=True)
def brent_min(knots, order, ctrl, lim, a, b, x, fx, tol, max_iter):
    """Brent's method (golden section + parabolic steps) for min V_lim on [a, b] from x."""
    buf = np.empty((3, 3))
    b3 = np.empty((3, order))
    ws = workspace(order)
    w = v = x
    fw = fv = fx
    d = e = 0.0
    for _ in range(max_iter):
        xm = 0.5 * (a + b)
        tol1 = tol * abs(x) + 1e-12
        tol2 = 2.0 * tol1
        if abs(x - xm) <= tol2 - 0.5 * (b - a):
            break
        use_golden = True
        if abs(e) > tol1:
            r = (x - w) * (fx - fv)
            q = (x - v) * (fx - fw)
            p = (x - v) * q - (x - w) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            if abs(p) < abs(0.5 * q * e) and p > q * (a - x) and p < q * (b - x):
                e = d
                d = p / q
                u = x + d
                if u - a < tol2 or b - u < tol2:
                    d = tol1 if xm >= x else -tol1
                use_golden = False
        if use_golden:
            e = (a - x) if x >= xm else (b - x)
            d = _GOLD * e
        u = x + d if abs(d) >= tol1 else x + (tol1 if d > 0 else -tol1)
        fu = _vlim_at(knots, order, ctrl, u, lim, buf, b3, ws)
        if fu <= fx:
            if u >= x:
                a = x
            else:
                b = x
            v, fv, w, fw, x, fx = w, fw, x, fx, u, fu
        else:
            if u < x:
                a = u
            else:
                b = u
            if fu <= fw or w == x:
                v, fv, w, fw = w, fw, u, fu
            elif fu <= fv or v == x or v == w:
                v, fv = u, fu
    return x, fx


@njit(cache=True)
def arc_length_between(knots, order, ctrl, u0, u1, gl_x, gl_w):
    buf = np.empty((2, 3))
    b2 = np.empty((2, order))
    return arc_length(knots, order, ctrl, u0, u1, gl_x, gl_w, buf, b2, workspace(order))


@njit(cache=True)
def _sample_vlim(k, u, lim, k_free):
    """V_lim of curvature k at u: v_max below the free curvature, and under the speed cap lim may carry."""
    v = lim[0] if k < k_free else vlim(k, lim[0], lim[1], lim[2], lim[3], lim[4])
    return min(v, speed_cap(u, lim)) if lim.shape[0] > 5 else v


@njit(cache=True)
def sample_path(knots, order, ctrl, u_grid, g_spans, g_basis, gl_x, gl_w, lim,
                s_out, kappa_out, vlim_out, crit_u, crit_s, crit_v):
    """Fill s, kappa and V_lim on the grid and the critical points; return their count.

    Arc length per grid cell is the Hermite-corrected trapezoid rule on the speed
    |C'| and its derivative (C'.C'')/|C'|, both known at the grid already: fourth
    order like Simpson's rule, with no extra path evaluations. Gauss-Legendre
    (gl_x, gl_w on [0, 1]) is used only for the short pieces up to critical points.
    """
    m = u_grid.shape[0]
    ders = np.empty((m, 3, 3))
    eval_grid(ctrl, g_spans, g_basis, ders)
    k_free = free_curvature(lim[0], lim[1], lim[2], lim[3], lim[4])
    speed_prev, dspeed_prev = 0.0, 0.0
    for i in range(m):
        d1 = ders[i, 1]
        d2 = ders[i, 2]
        speed, dspeed = _speed_terms(ders[i])
        if i == 0:
            s_out[0] = 0.0
        else:
            h = u_grid[i] - u_grid[i - 1]
            s_out[i] = s_out[i - 1] + hermite_length(h, speed_prev, dspeed_prev, speed, dspeed)
        speed_prev, dspeed_prev = speed, dspeed
        k = curvature(d1[0], d1[1], d1[2], d2[0], d2[1], d2[2])
        kappa_out[i] = k
        vlim_out[i] = _sample_vlim(k, u_grid[i], lim, k_free)
    # An end with |C'| = 0 (a piece split at a cusp) has no curvature: take its neighbour's. The motion
    # is at rest there, and a V_lim of 0 at the end sample would hold the whole first cell to 0.
    for end, near in ((0, 1), (m - 1, m - 2)):
        if m > 1 and kappa_out[end] == math.inf and kappa_out[near] < math.inf:
            kappa_out[end] = kappa_out[near]
            vlim_out[end] = _sample_vlim(kappa_out[near], u_grid[end], lim, k_free)
    # Coarse critical points: a sample strictly lower than both neighbours.
    n_crit = 0
    for i in range(1, m - 1):
        if vlim_out[i] < vlim_out[i - 1] and vlim_out[i] < vlim_out[i + 1] and n_crit < crit_u.shape[0]:
            uc, vc = brent_min(knots, order, ctrl, lim, u_grid[i - 1], u_grid[i + 1],
                               u_grid[i], vlim_out[i], 1e-7, 40)
            if uc >= u_grid[i]:
                sc = s_out[i] + arc_length_between(knots, order, ctrl, u_grid[i], uc, gl_x, gl_w)
            else:
                sc = s_out[i] - arc_length_between(knots, order, ctrl, uc, u_grid[i], gl_x, gl_w)
            crit_u[n_crit] = uc
            crit_s[n_crit] = sc
            crit_v[n_crit] = vc
            n_crit += 1
    return n_crit


