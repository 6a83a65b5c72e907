"""Compiled evaluation of a planned profile at given times."""
import numpy as np

from cobotplan._jit import njit
from cobotplan.profile._scurve import integrate, segment_phases


@njit(cache=True)
def sample_profile(node_s, node_v, seg_vp, seg_tc, seg_a, n, j_max, times):
    """s, v, a, j at sorted times (clamped to the end beyond the profile's duration).

    s is integrated on from one segment into the next, not reset to the node: a segment's solved
    duration covers its length only to ~1e-9 m, and a reset would be a position step at every node
    (a jerk spike at the setpoint period). The drift is removed by one uniform stretch at the end."""
    m = times.shape[0]
    out = np.zeros((m, 4))
    dur = np.empty(7)
    jerk = np.empty(7)
    k = 0
    t0 = 0.0
    s = node_s[0]
    for i in range(n - 1):
        segment_phases(node_v[i], seg_vp[i], node_v[i + 1], seg_tc[i], seg_a[i], j_max, dur, jerk)
        v, a = node_v[i], 0.0
        for p in range(7):
            T = dur[p]
            jp = jerk[p]
            while k < m and times[k] <= t0 + T:
                q = integrate(s, v, a, jp, times[k] - t0)
                out[k, 0], out[k, 1], out[k, 2], out[k, 3] = q.s, q.v, q.a, jp
                k += 1
            s, v, a = integrate(s, v, a, jp, T)
            t0 += T
    while k < m:
        out[k, 0] = s
        k += 1
    return out
