"""Timing a path that has cusps: one rest-to-rest motion per piece between cusps, joined in time.

Each piece's motion ends at rest on a whole period, so the joined setpoints stay on the dt grid and
the stop is a real one: v, a and j all return to zero at the cusp.
"""
from typing import Callable

import numpy as np

from cobotplan.path.bspline import BSpline
from cobotplan.path.cusps import Pieces, split_at_cusps
from cobotplan.profile.setpoints import Trajectory


def join(trajectories: list[Trajectory], u_breaks: np.ndarray) -> Trajectory:
    """One trajectory from pieces that each start and end at rest (the shared point appears once)."""
    if len(trajectories) == 1:
        return trajectories[0]
    edges = np.concatenate([[0.0], u_breaks, [1.0]])
    parts = {k: [] for k in ("t", "xyz", "s", "v", "a", "j", "u")}
    t0 = s0 = 0.0
    for k, tr in enumerate(trajectories):
        first = 0 if k == 0 else 1
        parts["t"].append(tr.t[first:] + t0)
        parts["s"].append(tr.s[first:] + s0)
        parts["u"].append(edges[k] + tr.u[first:] * (edges[k + 1] - edges[k]))
        for name in ("xyz", "v", "a", "j"):
            parts[name].append(getattr(tr, name)[first:])
        t0, s0 = t0 + tr.duration, s0 + float(tr.s[-1])
    dt = float(trajectories[0].t[1] - trajectories[0].t[0])
    t = np.arange(sum(p.size for p in parts["t"])) * dt  # the same grid, without summed rounding
    return Trajectory(t, np.vstack(parts["xyz"]), *(np.concatenate(parts[n]) for n in ("s", "v", "a", "j", "u")),
                      max(tr.feedrate_error for tr in trajectories), max(tr.end_gap_m for tr in trajectories))


def timed_with_stops(path: BSpline, time_piece: Callable[[BSpline], Trajectory]) -> tuple[Trajectory, Pieces]:
    """The path timed piece by piece, stopping at every cusp."""
    found = split_at_cusps(path)
    return join([time_piece(p) for p in found.pieces], found.breaks), found
