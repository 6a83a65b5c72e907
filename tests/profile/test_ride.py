"""The ride plan (profile/ride.py): a user's path timed near the jerk-limited optimum along it, exactly
within every limit. The size of the random suite: COBOTPLAN_RANDOM_PATHS (benchmarks/profile_optimality.py
runs 30)."""
import os

import numpy as np
import pytest
from ocp_reference import Guess, along_path

from cobotplan.path.bspline import BSpline
from cobotplan.profile._vlimit import vlim
from cobotplan.profile.limits import Limits
from cobotplan.profile.profiler import profile_path
from cobotplan.profile.setpoints import interpolate
from cobotplan.profile.types import ProfilerSettings, Segmentation
from cobotplan.verification.checks import verify_trajectory

RANDOM_PATHS = int(os.environ.get("COBOTPLAN_RANDOM_PATHS", "6"))
LIMIT_SETS = [Limits(), Limits(v_max=0.2, a_max=0.2, j_max=0.5), Limits(v_max=1.0, a_max=2.0, j_max=10.0)]
TIME_TOLERANCE = 1e-4      # the collocation's discretisation error, relative (as test_against_optimal_control)
COMPILED = ProfilerSettings(ride_cells=0)


def random_paths(seed: int, count: int) -> list[BSpline]:
    rng = np.random.default_rng(seed)
    return [BSpline(rng.uniform(-0.4, 0.4, size=(8, 3))) for _ in range(count)]


def vlim_at(path: BSpline, u: np.ndarray, lim: Limits) -> np.ndarray:
    return np.array([vlim(k, lim.v_max, lim.a_max, lim.j_max, lim.chord_error, lim.dt) for k in path.curvature(u)])


@pytest.mark.slow
@pytest.mark.parametrize("limits", LIMIT_SETS, ids=["paper", "medium", "fast"])
def test_random_paths_verify_and_sit_near_the_optimum_along_them(limits):
    """Issue 36's targets: median <= +1.0 %, max <= +2.5 % above the optimum, never below it."""
    gaps = []
    for path in random_paths(1, RANDOM_PATHS):
        traj = interpolate(path, profile_path(path, limits))
        assert verify_trajectory(traj, limits).ok
        best = along_path(path, limits, Guess(traj.t, traj.xyz, traj.v, traj.a, traj.j))
        assert best.converged, best.status
        gaps.append(traj.duration / best.time_s - 1)
    gaps = np.array(gaps)
    assert gaps.min() >= -TIME_TOLERANCE, gaps
    assert np.median(gaps) <= 0.010, gaps
    assert gaps.max() <= 0.025, gaps


def spiral() -> BSpline:
    """A long gentle bend: a spiral whose radius grows from 0.15 to 0.3 m over a turn, rising 0.1 m."""
    th = np.linspace(0.0, 2.0 * np.pi, 24)
    r = 0.15 + 0.15 * th / (2.0 * np.pi)
    return BSpline(np.column_stack([r * np.cos(th), r * np.sin(th), np.linspace(0.0, 0.1, th.size)]))


def test_the_speed_follows_vlim_over_a_long_gentle_bend():
    """Over the bend's middle half V_lim rises by a fifth; the speed stays within 0.5 % of it, where the
    compiled plans (zero acceleration at every node) step up to 20 % under it."""
    path, lim = spiral(), Limits(v_max=1.0, a_max=2.0, j_max=10.0)
    ratios = {}
    for name, settings in (("ride", ProfilerSettings()), ("compiled", COMPILED)):
        traj = interpolate(path, profile_path(path, lim, settings))
        v_lim = vlim_at(path, traj.u, lim)
        bend = np.flatnonzero(v_lim < 0.99 * lim.v_max)
        quarter = (bend[-1] - bend[0]) // 4
        middle = slice(bend[0] + quarter, bend[-1] - quarter)
        assert v_lim[middle].max() > 1.1 * v_lim[middle].min()  # V_lim does change over it
        ratios[name] = (traj.v[middle] / v_lim[middle]).min()
    assert ratios["ride"] >= 0.995, ratios
    assert ratios["compiled"] < 0.95, ratios   # what the ride plan improves on


def test_the_ride_plans_motion_is_exact_and_within_every_limit():
    """Sampled densely, the plan's s, v, a and j are each other's derivatives, and v <= V_lim (at the exact
    curvature), |a| <= a_max, |j| <= j_max hold everywhere, not only at its nodes."""
    lim = Limits(v_max=1.0, a_max=2.0, j_max=10.0)
    for path in random_paths(7, 2):
        prof = profile_path(path, lim)
        assert prof.segmentation is Segmentation.RIDE and prof.ride is not None
        t = np.linspace(0.0, prof.duration, 200_001)
        s, v, a, j = prof.evaluate(t).T
        dt = t[1] - t[0]
        np.testing.assert_allclose(np.gradient(s, dt)[1:-1], v[1:-1], rtol=0, atol=1e-6 * lim.v_max)
        np.testing.assert_allclose(np.gradient(v, dt)[1:-1], a[1:-1], rtol=0, atol=1e-4 * lim.a_max)
        jumps = np.abs(np.diff(j)) > 1e-3 * lim.j_max   # the jerk steps between cells: compare within them
        smooth = ~(np.r_[jumps, False] | np.r_[False, jumps])
        da = np.gradient(a, dt)
        assert np.max(np.abs(da[1:-1] - j[1:-1])[smooth[1:-1]]) <= 1e-3 * lim.j_max
        assert np.all(np.diff(s) >= 0) and v.min() >= 0.0
        assert np.abs(a).max() <= lim.a_max * (1 + 1e-9) and np.abs(j).max() <= lim.j_max * (1 + 1e-9)
        u = path.parameter_at(np.clip(s * path.length / s[-1], 0.0, path.length))
        assert np.max(v[::20] / vlim_at(path, u[::20], lim)) <= 1 + 1e-6
        assert s[-1] == pytest.approx(path.length, rel=1e-6) and v[-1] == pytest.approx(0.0, abs=1e-12)


def test_the_faster_plan_is_kept():
    """A straight line: the compiled plan's one S-curve is Ruckig's optimum, and the ride plan cannot beat it."""
    line = BSpline(np.linspace([0.0, 0.0, 0.0], [0.5, 0.2, 0.1], 8))
    lim = Limits(v_max=0.2, a_max=0.2, j_max=0.5)
    chosen, compiled = profile_path(line, lim), profile_path(line, lim, COMPILED)
    assert chosen.segmentation is Segmentation.CRITICAL_POINTS
    assert chosen.duration == compiled.duration
    for path in random_paths(3, 3):
        assert profile_path(path, lim).duration <= profile_path(path, lim, COMPILED).duration
