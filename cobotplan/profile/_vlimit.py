"""Compiled velocity limit along a path (NOTES.md Eq. 3) and its components."""
import math

from cobotplan._jit import njit
from cobotplan.profile.types import VLimitComponent

V_MAX, CHORD = int(VLimitComponent.V_MAX), int(VLimitComponent.CHORD)
CENTRIPETAL_ACC, CENTRIPETAL_JERK = int(VLimitComponent.CENTRIPETAL_ACC), int(VLimitComponent.CENTRIPETAL_JERK)


@njit(cache=True)
def curvature(d1x, d1y, d1z, d2x, d2y, d2z):
    cx = d1y * d2z - d1z * d2y
    cy = d1z * d2x - d1x * d2z
    cz = d1x * d2y - d1y * d2x
    speed = math.sqrt(d1x * d1x + d1y * d1y + d1z * d1z)
    if speed < 1e-300:
        return math.inf
    return math.sqrt(cx * cx + cy * cy + cz * cz) / (speed * speed * speed)


@njit(cache=True)
def vlim_component(kappa, which, v_max, a_max, j_max, chord_error, dt):
    if which == V_MAX:
        return v_max
    if kappa <= 0.0:
        return math.inf
    if which == CHORD:
        rho = 1.0 / kappa
        arg = 2.0 * rho * chord_error - chord_error * chord_error
        # a circle no wider than the chord error (2 rho <= delta) keeps every chord within it
        return (2.0 / dt) * math.sqrt(arg) if arg > 0.0 else math.inf
    if which == CENTRIPETAL_ACC:
        return math.sqrt(a_max / kappa)
    return (j_max / (kappa * kappa)) ** (1.0 / 3.0)


@njit(cache=True)
def free_curvature(v_max, a_max, j_max, chord_error, dt):
    """The curvature below which V_lim = v_max: every other component decreases with kappa."""
    k_acc = a_max / (v_max * v_max)
    k_jerk = math.sqrt(j_max / (v_max * v_max * v_max))
    half_step = 0.5 * v_max * dt
    k_chord = 2.0 * chord_error / (half_step * half_step + chord_error * chord_error)
    return (1.0 - 1e-12) * min(k_acc, min(k_jerk, k_chord))


@njit(cache=True)
def vlim(kappa, v_max, a_max, j_max, chord_error, dt):
    best = v_max
    for which in range(1, 4):
        best = min(best, vlim_component(kappa, which, v_max, a_max, j_max, chord_error, dt))
    return best


@njit(cache=True)
def binding_component(kappa, v_max, a_max, j_max, chord_error, dt):
    best, arg = v_max, V_MAX
    for which in range(1, 4):
        v = vlim_component(kappa, which, v_max, a_max, j_max, chord_error, dt)
        if v < best:
            best, arg = v, which
    return arg
