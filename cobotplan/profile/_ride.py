"""Compiled cells of the ride plan (profile/ride.py): their exact motion, durations and samples.

A regular cell of length h has the acceleration a linear in arc length, a' = q = (a1 - a0) / h, so
b = v^2 is quadratic in s and the jerk is j = q v. In time that is the linear ODE v'' = q v, solved in
closed form (cosh / sinh for q > 0, cos / sin for q < 0, its series where q t^2 is small). A cell that
starts (ends) at rest is crossed at one constant jerk from (to) rest: a v = 0, a = 0 end cannot be left
with a' finite. Each cell starts from the state the previous one ended in, so v and a are continuous.
"""
import math

import numpy as np

from cobotplan._jit import njit

REGULAR, LAUNCH, LAND = 0, 1, 2
SERIES = 0.05   # |q t^2| below which the series are used: their first dropped term is below 1e-14
NEWTON_STEPS = 12


@njit(cache=True)
def _basis(q, t):
    """(C, S, M) with v(t) = v0 C + a0 S and s(t) = v0 S + a0 M for v'' = q v."""
    x = q * t * t
    if abs(x) < SERIES:
        c = 1.0 + x * (1.0 / 2 + x * (1.0 / 24 + x * (1.0 / 720 + x / 40320)))
        s = t * (1.0 + x * (1.0 / 6 + x * (1.0 / 120 + x * (1.0 / 5040 + x / 362880))))
        m = t * t * (0.5 + x * (1.0 / 24 + x * (1.0 / 720 + x * (1.0 / 40320 + x / 3628800))))
        return c, s, m
    w = math.sqrt(abs(q))
    if q > 0.0:
        return math.cosh(w * t), math.sinh(w * t) / w, (math.cosh(w * t) - 1.0) / q
    return math.cos(w * t), math.sin(w * t) / w, (1.0 - math.cos(w * t)) / -q


@njit(cache=True)
def cell_state(kind, v0, a0, q, jerk, t):
    """(distance, v, a, j) after t [s] in a cell entered at (v0, a0)."""
    if kind == REGULAR:
        c, s, m = _basis(q, t)
        v = v0 * c + a0 * s
        return v0 * s + a0 * m, v, v0 * q * s + a0 * c, q * v
    # constant jerk (from rest, or to rest)
    return v0 * t + 0.5 * a0 * t * t + jerk * t * t * t / 6.0, v0 + a0 * t + 0.5 * jerk * t * t, a0 + jerk * t, jerk


@njit(cache=True)
def cell_motion(kind, h, v0, a0, v1, a1):
    """(duration, q, jerk) of a cell of length h entered at (v0, a0); v1, a1 are the plan's end values.
    Duration inf where the cell cannot be crossed (v reaches 0 inside it)."""
    if kind == LAUNCH:
        if v1 <= 0.0 or a1 <= 0.0:
            return math.inf, 0.0, 0.0
        return 2.0 * v1 / a1, 0.0, a1 * a1 / (2.0 * v1)
    if kind == LAND:
        if v0 <= 0.0 or a0 >= 0.0:
            return math.inf, 0.0, 0.0
        return -2.0 * v0 / a0, 0.0, a0 * a0 / (2.0 * v0)
    q = (a1 - a0) / h
    # b(x) = v0^2 + 2 a0 x + q x^2 must stay positive over the cell
    if q > 0.0 and a0 < 0.0 and -a0 / q < h and v0 * v0 - a0 * a0 / q <= 0.0:
        return math.inf, q, 0.0
    # Simpson's rule on dt = ds / v, then Newton on s(t) = h (s' = v > 0)
    bm = v0 * v0 + a0 * h + 0.25 * q * h * h
    if v0 <= 0.0 or v1 <= 0.0 or bm <= 0.0:
        return math.inf, q, 0.0
    t = h / 6.0 * (1.0 / v0 + 4.0 / math.sqrt(bm) + 1.0 / v1)
    for _ in range(NEWTON_STEPS):
        d, v, _, _ = cell_state(REGULAR, v0, a0, q, 0.0, t)
        if v <= 0.0:
            return math.inf, q, 0.0
        step = (d - h) / v
        t -= step
        if abs(step) <= 1e-15 * t:
            break
    return t, q, 0.0


@njit(cache=True)
def plan_cells(s, v, a, kinds, durations, qs, jerks, entry_v, entry_a):
    """Each cell's duration, q and jerk, entered at the state the previous one left; the total duration."""
    n = s.shape[0]
    v0, a0 = v[0], a[0]
    total = 0.0
    for i in range(n - 1):
        h = s[i + 1] - s[i]
        entry_v[i], entry_a[i] = v0, a0
        T, q, jk = cell_motion(kinds[i], h, v0, a0, v[i + 1], a[i + 1])
        durations[i], qs[i], jerks[i] = T, q, jk
        if not math.isfinite(T):
            return math.inf
        total += T
        if kinds[i] == REGULAR:
            _, v0, a0, _ = cell_state(REGULAR, v0, a0, q, 0.0, T)
        else:
            v0, a0 = v[i + 1], a[i + 1]
    return total


@njit(cache=True)
def sample_cells(s, kinds, durations, qs, jerks, entry_v, entry_a, times):
    """s, v, a, j at sorted times (clamped to the end beyond the plan's duration)."""
    m = times.shape[0]
    n = s.shape[0]
    out = np.zeros((m, 4))
    k = 0
    t0 = 0.0
    for i in range(n - 1):
        T = durations[i]
        while k < m and times[k] <= t0 + T:
            d, vv, aa, jj = cell_state(kinds[i], entry_v[i], entry_a[i], qs[i], jerks[i], times[k] - t0)
            out[k, 0], out[k, 1], out[k, 2], out[k, 3] = s[i] + d, vv, aa, jj
            k += 1
        t0 += T
    while k < m:
        out[k, 0] = s[n - 1]
        k += 1
    return out
