"""The manual baseline: straight segments through the waypoints, stopping at each (G01-like)."""
import numpy as np

from cobotplan.path.bspline import BSpline
from cobotplan.profile.profiler import profile_path
from cobotplan.profile.setpoints import Trajectory, interpolate


def manual_trajectory(route: np.ndarray, limits) -> Trajectory:
    """Every segment is its own rest-to-rest S-curve; the setpoints are joined end to start."""
    parts = []
    t0 = s0 = 0.0
    for a, b in zip(route[:-1], route[1:]):
        line = BSpline.line(a, b)
        tr = interpolate(line, profile_path(line, limits))
        skip = 1 if parts else 0  # the joint appears once
        parts.append((tr.t[skip:] + t0, tr.xyz[skip:], tr.s[skip:] + s0, tr.v[skip:], tr.a[skip:], tr.j[skip:],
                      tr.u[skip:], tr.feedrate_error))
        t0 += tr.t[-1]
        s0 += tr.s[-1]
    cols = [np.concatenate([p[k] for p in parts]) for k in range(7)]
    fe = max(p[7] for p in parts)
    return Trajectory(*cols, feedrate_error=fe, end_gap_m=0.0)
