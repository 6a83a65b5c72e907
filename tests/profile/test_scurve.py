"""The 1-D segment is time-optimal: ruckig gives the same duration for the same problem."""
import numpy as np
import pytest
import ruckig

from cobotplan.profile import _scurve
from tests.conftest import SUITE_SIZE


def ruckig_duration(v0, v1, distance, v_max, a_max, j_max):
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [v0], [0.0]
    inp.target_position, inp.target_velocity, inp.target_acceleration = [distance], [v1], [0.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v_max], [a_max], [j_max]
    traj = ruckig.Trajectory(1)
    result = ruckig.Ruckig(1).calculate(inp, traj)
    assert result == ruckig.Result.Working
    return traj.duration


def ours(v0, v1, distance, v_max, a_max, j_max):
    vp, tc = _scurve.plan_segment(v0, v1, distance, v_max, a_max, j_max)
    assert vp != _scurve.INFEASIBLE
    return _scurve.segment_duration(v0, vp, v1, tc, a_max, j_max)


KINDS = ["rest", "unequal", "tiny", "no_v_max", "no_a_max"]


def _case(rng, kind):
    v_max, a_max, j_max = rng.uniform(0.02, 2.0), rng.uniform(0.02, 2.0), rng.uniform(0.02, 5.0)
    v0 = v1 = 0.0
    if kind != "rest":
        v0, v1 = rng.uniform(0, v_max, 2)
    d_min = _scurve.change_distance(min(v0, v1), max(v0, v1), a_max, j_max)
    if kind == "tiny":
        extra = 10 ** rng.uniform(-9, -4)
    elif kind == "no_v_max":    # too short to reach v_max
        extra = rng.uniform(0, 1) * (_scurve._peak_distance(v0, v_max, v1, a_max, j_max) - d_min)
    elif kind == "no_a_max":    # jerk-only: the rise never saturates a_max
        j_max = a_max * a_max / (v_max * rng.uniform(1.5, 10))
        d_min = _scurve.change_distance(min(v0, v1), max(v0, v1), a_max, j_max)
        extra = rng.exponential(0.5)
    else:
        extra = rng.exponential(1.0) * 10 ** rng.uniform(-3, 0.5)
    return v0, v1, d_min + extra, v_max, a_max, j_max


@pytest.mark.parametrize("kind", KINDS)
def test_duration_equals_ruckig(kind):
    rng = np.random.default_rng(KINDS.index(kind))
    n = max(SUITE_SIZE // 5, 2000)
    worst = 0.0
    for _ in range(n):
        case = _case(rng, kind)
        t_ours, t_ref = ours(*case), ruckig_duration(*case)
        worst = max(worst, abs(t_ours - t_ref) / t_ref)
    assert worst <= 1e-6


def test_closed_form_rest_to_rest_no_limit_reached():
    j, L = 0.15, 1e-3   # far too short to reach v_max or a_max
    assert ours(0, 0, L, 0.1, 0.1, j) == pytest.approx((32 * L / j) ** (1 / 3), rel=1e-12)


def test_closed_form_all_limits_reached():
    L = 0.5
    assert ours(0, 0, L, 0.1, 0.1, 0.15) == pytest.approx(L / 0.1 + 0.1 / 0.1 + 0.1 / 0.15, rel=1e-12)


def test_too_short_is_reported_infeasible():
    d_min = _scurve.change_distance(0.0, 0.1, 0.1, 0.15)
    vp, _ = _scurve.plan_segment(0.0, 0.1, 0.5 * d_min, 0.1, 0.1, 0.15)
    assert vp == _scurve.INFEASIBLE


def test_reach_velocity_inverts_change_distance(rng):
    for _ in range(2000):
        v0 = rng.uniform(0, 0.1)
        v1 = rng.uniform(v0, 0.1)
        d = _scurve.change_distance(v0, v1, 0.1, 0.15)
        assert _scurve.reach_velocity(v0, d, 1.0, 0.1, 0.15) == pytest.approx(v1, rel=1e-9, abs=1e-12)
