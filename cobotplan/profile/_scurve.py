"""Compiled 1-D jerk-limited velocity changes and seven-phase S-curve segments.

Every velocity change starts and ends at zero acceleration. Its acceleration
profile is symmetric, so the distance it covers is (v0 + v1) / 2 * T exactly.
A segment is: rise v0 -> vp, cruise at vp, fall vp -> v1 (vp >= max(v0, v1)).
Phase layout (7 durations, 7 jerks): +j, 0, -j | cruise | -j, 0, +j.
"""
import math
from collections import namedtuple

from cobotplan._jit import njit

INFEASIBLE = -1.0

MotionState = namedtuple("MotionState", ["s", "v", "a"])  # arc length [m], speed [m/s], acceleration [m/s^2]


@njit(cache=True)
def integrate(s, v, a, jerk, tau):
    """The state after tau [s] at constant jerk: the one closed form every phase is stepped and sampled
    with. Each increment is summed first, then added to the state (the larger term, once)."""
    return MotionState(s + (v * tau + 0.5 * a * tau * tau + jerk * tau * tau * tau / 6.0),
                       v + (a * tau + 0.5 * jerk * tau * tau),
                       a + jerk * tau)


@njit(cache=True)
def change_time(dv, a_max, j_max):
    """Minimum time of a velocity change |dv| from and to zero acceleration."""
    dv = abs(dv)
    if dv * j_max >= a_max * a_max:
        return dv / a_max + a_max / j_max
    return 2.0 * math.sqrt(dv / j_max)


@njit(cache=True)
def change_distance(v0, v1, a_max, j_max):
    return 0.5 * (v0 + v1) * change_time(v1 - v0, a_max, j_max)


@njit(cache=True)
def reach_velocity(v0, distance, v_max, a_max, j_max):
    """Highest v1 >= v0 (<= v_max) that a rise from v0 reaches within distance."""
    if distance <= 0.0:
        return v0
    if v0 >= v_max:
        return v_max
    if change_distance(v0, v_max, a_max, j_max) <= distance:
        return v_max
    dv_sat = a_max * a_max / j_max
    if change_distance(v0, v0 + dv_sat, a_max, j_max) <= distance:
        # (v0 + dv/2)(dv/a + a/j) = L: quadratic in dv
        qa = 0.5 / a_max
        qb = v0 / a_max + 0.5 * a_max / j_max
        qc = v0 * a_max / j_max - distance
        dv = (-qb + math.sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa)
    else:
        # (2 v0 + x^2) x = L sqrt(j), x = sqrt(dv): one real root (Cardano), then Newton polish
        p = 2.0 * v0
        q = distance * math.sqrt(j_max)
        disc = math.sqrt(0.25 * q * q + p * p * p / 27.0)
        x = math.copysign(abs(0.5 * q + disc) ** (1.0 / 3.0), 0.5 * q + disc)
        y = 0.5 * q - disc
        x += math.copysign(abs(y) ** (1.0 / 3.0), y)
        for _ in range(3):
            f = x * x * x + p * x - q
            df = 3.0 * x * x + p
            if df <= 0.0:
                break
            x -= f / df
        dv = x * x
    return min(v0 + dv, v_max)


@njit(cache=True)
def _peak_distance(v0, vp, v1, a_max, j_max):
    return change_distance(v0, vp, a_max, j_max) + change_distance(v1, vp, a_max, j_max)


@njit(cache=True)
def plan_segment(v0, v1, distance, v_cap, a_max, j_max):
    """Time-optimal segment: returns (v_peak, t_cruise), or (INFEASIBLE, 0) if too short."""
    v_lo = max(v0, v1)
    d_min = _peak_distance(v0, v_lo, v1, a_max, j_max)
    if distance < d_min * (1.0 - 1e-12) - 1e-15:
        return INFEASIBLE, 0.0
    if v_cap <= v_lo:
        return v_lo, max(distance - d_min, 0.0) / max(v_lo, 1e-300) if v_lo > 0.0 else 0.0
    d_cap = _peak_distance(v0, v_cap, v1, a_max, j_max)
    if d_cap <= distance:
        return v_cap, (distance - d_cap) / v_cap
    # D(vp) is increasing in vp: bisection to the last bit (about 60 steps).
    lo, hi = v_lo, v_cap
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        if _peak_distance(v0, mid, v1, a_max, j_max) <= distance:
            lo = mid
        else:
            hi = mid
    return lo, 0.0


@njit(cache=True)
def _fill_change(dv, a_max, j_max, sign, dur, jerk, first):
    if dv * j_max >= a_max * a_max:
        tj = a_max / j_max
        ta = dv / a_max - tj
    else:
        tj = math.sqrt(dv / j_max)
        ta = 0.0
    dur[first] = tj
    dur[first + 1] = ta
    dur[first + 2] = tj
    jerk[first] = sign * j_max
    jerk[first + 1] = 0.0
    jerk[first + 2] = -sign * j_max


@njit(cache=True)
def segment_phases(v0, vp, v1, t_cruise, a_max, j_max, dur, jerk):
    """Fill the 7 phase durations and jerks of a planned segment."""
    _fill_change(vp - v0, a_max, j_max, 1.0, dur, jerk, 0)
    dur[3] = t_cruise
    jerk[3] = 0.0
    _fill_change(vp - v1, a_max, j_max, -1.0, dur, jerk, 4)


@njit(cache=True)
def segment_duration(v0, vp, v1, t_cruise, a_max, j_max):
    return change_time(vp - v0, a_max, j_max) + t_cruise + change_time(vp - v1, a_max, j_max)


@njit(cache=True)
def gentlest_acceleration(v0, v1, distance, a_max, j_max):
    """The plateau acceleration whose change v0 -> v1 (no cruise) covers exactly distance.

    The change lasts T = 2 distance / (v0 + v1) and, with plateau a, dv / a + a / j_max:
    a is the smaller root of a^2 - T j a + dv j = 0 (at most sqrt(dv j), where the plateau
    vanishes), in the form that keeps its digits. Clamped to a_max (rounding at the shortest
    distance the change needs)."""
    dv = abs(v1 - v0)
    if dv <= 0.0 or v0 + v1 <= 0.0:
        return a_max
    b = 2.0 * distance / (v0 + v1) * j_max
    disc = b * b - 4.0 * dv * j_max
    a = 2.0 * dv * j_max / (b + math.sqrt(disc)) if disc > 0.0 else math.sqrt(dv * j_max)
    return min(a, a_max)


@njit(cache=True)
def velocity_passes(node_s, node_v, seg_cap, n, v_max, a_max, j_max):
    """Forward then backward: lower each node velocity to what a jerk-limited change from its
    neighbour reaches over their distance (segment speed at most min(v_max, seg_cap))."""
    for i in range(n - 1):
        vc = min(v_max, seg_cap[i])
        node_v[i + 1] = min(node_v[i + 1], reach_velocity(node_v[i], node_s[i + 1] - node_s[i], vc, a_max, j_max))
    for i in range(n - 2, -1, -1):
        vc = min(v_max, seg_cap[i])
        node_v[i] = min(node_v[i], reach_velocity(node_v[i + 1], node_s[i + 1] - node_s[i], vc, a_max, j_max))
