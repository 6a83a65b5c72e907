"""The manual baseline stops at every waypoint and is the sum of its rest-to-rest segments."""
import numpy as np
import pytest

from cobotplan.baselines.manual import manual_trajectory
from cobotplan.path.bspline import BSpline
from cobotplan.profile.limits import Limits
from cobotplan.profile.profiler import profile_path

LIM = Limits()
ROUTE = np.array([[0.0, 0.0, 0.3], [0.2, 0.0, 0.3], [0.2, 0.15, 0.4]])


def test_manual_route_stops_at_each_waypoint():
    tr = manual_trajectory(ROUTE, LIM)
    for p in ROUTE:
        k = int(np.argmin(np.linalg.norm(tr.xyz - p, axis=1)))
        assert np.linalg.norm(tr.xyz[k] - p) < 1e-12
        assert abs(tr.v[k]) < 1e-9
    assert np.all(np.diff(tr.t) > 0)


def test_manual_time_is_the_sum_of_its_segments():
    parts = [profile_path(BSpline.line(a, b), LIM).duration for a, b in zip(ROUTE[:-1], ROUTE[1:])]
    dt = LIM.dt
    expected = sum(np.ceil(p / dt - 1e-9) * dt for p in parts)
    assert manual_trajectory(ROUTE, LIM).duration == pytest.approx(expected, abs=1e-9)
