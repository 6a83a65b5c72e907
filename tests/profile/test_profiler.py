import numpy as np
import pytest

from cobotplan.profile.limits import Limits
from cobotplan.path.bspline import BSpline
from cobotplan.profile._vlimit import vlim
from cobotplan.profile.profiler import profile_path
from cobotplan.profile.setpoints import interpolate
from cobotplan.profile.types import PlanStatus, ProfilerSettings, Segmentation
from support import topp_paths, topp_time

PAPER = Limits()


def straight(length):
    return BSpline(np.linspace([0.1, -0.2, 0.3], [0.1 + length, -0.2, 0.3], 8))


@pytest.mark.parametrize("length, seconds", [(0.4601, 6.268), (0.8617, 10.284), (0.7632, 9.299), (0.1000, 2.775)])
def test_paper_straight_moves(length, seconds):
    path = straight(length)
    traj = interpolate(path, profile_path(path, PAPER))
    assert traj.duration == pytest.approx(seconds, abs=1e-3)


def curved_paths(rng, n):
    for _ in range(n):
        yield BSpline(rng.uniform(-0.5, 0.5, size=(8, 3)))
    # nearly constant curvature: a quarter circle, where V_lim is flat
    th = np.linspace(0, np.pi / 2, 12)
    yield BSpline.through(np.column_stack([0.2 * np.cos(th), 0.2 * np.sin(th), 0.0 * th]))


@pytest.mark.parametrize("j_max", [0.15, 1.0, 1000.0])
def test_profile_stays_under_vlim_everywhere(rng, j_max):
    """Both plans (critical points at low jerk, the grid at high jerk), next to critical points too:
    at j_max = 1 a bound that ignored the minimum inside a cell let v exceed V_lim by 1.3 %."""
    lim = PAPER.replace(j_max=j_max)
    for path in curved_paths(rng, 12):
        prof = profile_path(path, lim)
        assert prof.status.trusted
        traj = interpolate(path, prof)
        kappa = path.curvature(traj.u)
        cap = np.array([vlim(k, *lim.as_array()) for k in kappa])
        # independent of the planner's grid: V_lim at every setpoint's exact parameter
        assert np.all(traj.v <= cap * (1 + 1e-4) + 1e-9), np.max(traj.v / cap)
        assert np.all(np.isfinite(traj.table()))


@pytest.fixture(scope="module")
def topp_references():
    """The test paths with their TOPP times. TOPP here is acceleration-limited: one reference per path
    serves every j_max."""
    rng = np.random.default_rng(20240816)
    paths = topp_paths(rng) + [BSpline(rng.uniform(-0.4, 0.4, size=(int(rng.integers(4, 12)), 3)))
                                for _ in range(4)]
    return [(path, topp_time(path, PAPER)) for path in paths]


@pytest.mark.parametrize("j_max", [0.15, 1.0, 10.0, 1000.0])
def test_never_faster_than_topp(topp_references, j_max):
    lim = PAPER.replace(j_max=j_max)
    for path, reference in topp_references:
        assert profile_path(path, lim).duration >= reference * (1 - 1e-4)


def test_converges_to_topp_as_jerk_grows(topp_references):
    for path, reference in topp_references:
        ratio = {j: profile_path(path, PAPER.replace(j_max=j)).duration / reference for j in (10.0, 100.0, 1000.0)}
        assert ratio[1000.0] <= 1.005, ratio
        assert ratio[1000.0] <= ratio[100.0] <= ratio[10.0], ratio


def test_grid_plan_wins_where_jerk_is_cheap(rng):
    """At j_max = 1000 the paper's critical-point plan alone is 0.5-2 % slower than TOPP. (The compiled
    plans only: the ride plan is not tried.)"""
    lim = PAPER.replace(j_max=1000.0)
    compiled = ProfilerSettings(ride_cells=0)
    for path in topp_paths(rng):
        chosen = profile_path(path, lim, compiled)
        critical_only = profile_path(path, lim, ProfilerSettings(grid_gate=0.0, ride_cells=0))
        assert chosen.segmentation is Segmentation.GRID
        assert critical_only.segmentation is Segmentation.CRITICAL_POINTS
        assert chosen.duration < critical_only.duration * (1 - 1e-3)
        # the paper's limits: jerk binds, the grid plan is not even tried
        assert profile_path(path, PAPER, compiled).segmentation is Segmentation.CRITICAL_POINTS


@pytest.mark.parametrize("j_max", [0.15, 1000.0])
def test_written_setpoints_respect_limits_by_finite_differences(rng, j_max):
    """Independent of cobotplan.verification.checks: plain differences of the positions, 2 % slack."""
    lim = PAPER.replace(j_max=j_max)
    for path in curved_paths(rng, 4):
        traj = interpolate(path, profile_path(path, lim))
        p, dt, h = traj.xyz, lim.dt, 20
        speed = np.linalg.norm(np.diff(p, axis=0), axis=1) / dt
        acc = (speed[h:] - speed[:-h]) / (h * dt)
        jerk = (acc[h:] - acc[:-h]) / (h * dt)
        a_vec = (p[2 * h:] - 2 * p[h:-h] + p[:-2 * h]) / (h * dt) ** 2
        tan = p[2 * h:] - p[:-2 * h]
        tan /= np.maximum(np.linalg.norm(tan, axis=1), 1e-300)[:, None]
        a_n = np.linalg.norm(a_vec - (a_vec * tan).sum(axis=1)[:, None] * tan, axis=1)
        assert speed.max() <= lim.v_max * 1.02
        assert np.abs(acc).max() <= lim.a_max * 1.02
        assert np.abs(jerk).max() <= lim.j_max * 1.02
        assert a_n.max() <= lim.a_max * 1.02
        # chord error: largest distance of the path between two setpoints from their chord
        u_mid = 0.5 * (traj.u[1:] + traj.u[:-1])
        mid = path.evaluate(u_mid)
        a, b = p[:-1], p[1:]
        ab = b - a
        t = np.clip(((mid - a) * ab).sum(axis=1) / np.maximum((ab * ab).sum(axis=1), 1e-300), 0, 1)
        dev = np.linalg.norm(mid - (a + t[:, None] * ab), axis=1)
        assert dev.max() <= lim.chord_error * 1.02


def test_end_point_and_whole_periods():
    path = BSpline(np.array([[0, 0, 0], [0.1, 0.1, 0], [0.2, -0.1, 0.1], [0.3, 0, 0.2]]))
    prof = profile_path(path, PAPER)
    traj = interpolate(path, prof)
    np.testing.assert_array_equal(traj.xyz[-1], path.end)
    assert traj.duration == pytest.approx(np.ceil(prof.duration / PAPER.dt) * PAPER.dt, abs=1e-12)
    assert traj.v[-1] == pytest.approx(0, abs=1e-12)
    assert traj.feedrate_error < 1e-4


def test_tight_corner_is_slow_but_valid():
    path = BSpline(np.array([[0, 0, 0], [0.1, 0, 0], [0.1, 0.0005, 0], [0.1, 0.1, 0]]), order=3)
    prof = profile_path(path, PAPER)
    assert prof.status in (PlanStatus.OK, PlanStatus.CORRECTED)
    assert np.all(np.isfinite(prof.node_v)) and prof.duration > 0


def test_setpoints_have_no_jerk_spike_where_a_period_crosses_a_knot(rng):
    """Period by period (stride 1), where a 1e-10 m position error is a 0.3 m/s^3 jerk spike at 1 ms:
    the arc length of a period that crosses a knot must be as exact as one inside a span. Fast limits
    and many knots, so max-jerk phases cross several; the profile's own jerk is the reference."""
    lim = Limits(v_max=1.0, a_max=2.0, j_max=10.0)
    for _ in range(3):
        # a wandering path of 21 control points: 18 inner knots, an uneven parameterisation at each
        ctrl = np.cumsum(rng.uniform(-0.05, 0.05, size=(21, 3)) + [0.04, 0.0, 0.0], axis=0)
        path = BSpline(ctrl)
        traj = interpolate(path, profile_path(path, lim))
        speed = np.linalg.norm(np.diff(traj.xyz, axis=0), axis=1) / lim.dt
        jerk = np.diff(speed, 2) / lim.dt**2
        assert np.abs(jerk).max() <= np.abs(traj.j).max() * (1 + 1e-3) + 1e-3
