"""An extra speed cap along the path (SpeedCaps): the profile stays under it and under V_lim."""
import numpy as np
import pytest

from cobotplan.path.bspline import BSpline
from cobotplan.profile.limits import Limits, SpeedCaps, kernel_limits
from cobotplan.profile.profiler import PathGrid, profile_path
from cobotplan.profile.setpoints import interpolate
from cobotplan.profile.types import ProfilerSettings
from tests.conftest import SUITE_SIZE

CAPPED = ProfilerSettings(max_nodes=8192, max_critical=4096)
CASES = max(SUITE_SIZE // 1000, 3)   # seeded random paths and caps per limit set (10 by default)


def _random_caps(rng, v_max: float) -> SpeedCaps:
    u = np.linspace(0.0, 1.0, int(rng.integers(8, 60)))
    return SpeedCaps(u, v_max * rng.uniform(0.1, 1.3, u.size))


@pytest.mark.parametrize("limits", [Limits(), Limits(v_max=1.0, a_max=2.0, j_max=10.0),
                                    Limits(v_max=0.5, a_max=5.0, j_max=1000.0)])
def test_the_setpoints_stay_under_a_random_cap_and_take_no_less_time_than_without_it(rng, limits):
    for _ in range(CASES):
        path = BSpline(rng.uniform(-0.4, 0.4, size=(8, 3)))
        caps = _random_caps(rng, limits.v_max)
        free = profile_path(path, limits, CAPPED)
        capped = profile_path(path, limits, CAPPED, caps)
        assert capped.status.trusted
        traj = interpolate(path, capped)
        cap_at = np.interp(traj.u, caps.u, caps.v_m_s)
        assert np.max(traj.v / cap_at) <= 1.0 + 1e-3
        assert capped.duration >= free.duration - limits.dt
        # the samples' V_lim is the lower of the curvature's and the cap
        assert np.all(capped.samples.vlim <= np.interp(capped.samples.u, caps.u, caps.v_m_s) * (1 + 1e-12))
        uncapped = PathGrid.for_path(path, CAPPED, caps.u).sample(path.ctrl, limits)   # the same samples
        assert np.array_equal(uncapped.u, capped.samples.u)
        assert np.all(capped.samples.vlim <= uncapped.vlim * (1 + 1e-12))


def test_a_cap_above_the_speed_limit_everywhere_changes_nothing(paper_limits):
    path = BSpline(np.array([[0, 0, 0], [0.2, 0.1, 0], [0.3, 0.3, 0.1], [0.5, 0.3, 0.2], [0.7, 0.1, 0.2]]))
    high = SpeedCaps(np.array([0.0, 0.5, 1.0]), np.full(3, 2.0 * paper_limits.v_max))
    assert profile_path(path, paper_limits, caps=high).duration == profile_path(path, paper_limits).duration


def test_a_dip_in_the_cap_slows_a_straight_move_by_about_its_length_at_that_speed():
    limits = Limits(v_max=1.0, a_max=2.0, j_max=10.0)
    path = BSpline(np.linspace([0.0, 0.0, 0.0], [2.0, 0.0, 0.0], 8))
    u = np.linspace(0.0, 1.0, 201)
    caps = SpeedCaps(u, np.where(np.abs(u - 0.5) <= 0.1, 0.25, 5.0))   # 0.4 m at 0.25 m/s, mid-path
    free, capped = profile_path(path, limits), profile_path(path, limits, CAPPED, caps)
    extra = capped.duration - free.duration
    # 0.4 m at 0.25 instead of 1 m/s: 1.2 s more, plus slowing down and speeding up again
    assert 1.2 < extra < 1.2 + 2 * (0.75 / 2.0 + 2.0 / 10.0) + 0.1


def test_the_kernels_get_the_caps_after_the_five_limits(paper_limits):
    caps = SpeedCaps(np.array([0.0, 1.0]), np.array([0.05, 0.08]))
    assert kernel_limits(paper_limits).tolist() == paper_limits.as_array().tolist()
    assert kernel_limits(paper_limits, caps).tolist() == [*paper_limits.as_array(), 2.0, 0.0, 1.0, 0.05, 0.08]


@pytest.mark.parametrize("u, v, field", [([0.0, 1.0], [0.1], "as many"), ([0.0, 0.0, 1.0], [0.1] * 3, "increasing"),
                                         ([0.0, 1.0], [0.1, 0.0], "> 0"), ([0.0, 1.0], [0.1, np.nan], "> 0")])
def test_caps_that_are_not_a_speed_per_parameter_are_refused(u, v, field):
    with pytest.raises(ValueError, match=field):
        SpeedCaps(np.array(u), np.array(v))
