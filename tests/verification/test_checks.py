"""The setpoint checker judges from positions alone: clean motions pass, each broken limit is named."""
import numpy as np

from cobotplan.geometry.shapes import KeepOuts, Role, Shape, ShapeKind
from cobotplan.path.bspline import BSpline
from cobotplan.profile.limits import Limits
from cobotplan.profile.profiler import profile_path
from cobotplan.profile.setpoints import interpolate
from cobotplan.verification.checks import verify_setpoints

LIM = Limits()


def _straight():
    path = BSpline.line([0.0, 0.0, 0.3], [0.4, 0.0, 0.3])
    return interpolate(path, profile_path(path, LIM))


def test_a_profiled_motion_passes():
    tr = _straight()
    rep = verify_setpoints(tr.t, tr.xyz, LIM, start=[0.0, 0.0, 0.3], end=[0.4, 0.0, 0.3])
    assert rep.ok, rep.failures()


def test_the_same_motion_twice_as_fast_breaks_speed_acceleration_and_jerk():
    tr = _straight()
    t = tr.t[: (tr.t.size + 1) // 2]
    rep = verify_setpoints(t, tr.xyz[::2][: t.size], LIM)
    failed = {c.name for c in rep.checks if not c.ok}
    assert {"speed", "tangential acceleration (stride 1)", "tangential jerk (stride 10)"} <= failed


def test_endpoints_and_clearance_are_checked():
    tr = _straight()
    wrong_end = verify_setpoints(tr.t, tr.xyz, LIM, start=[0.0, 0.0, 0.3], end=[0.5, 0.0, 0.3])
    assert [c.name for c in wrong_end.checks if not c.ok] == ["end point"]
    ball = KeepOuts((Shape("ball", ShapeKind.SPHERE, (0.2, 0.0, 0.35, 0.04), 0.02, Role.OBSTACLE),))
    hit = verify_setpoints(tr.t, tr.xyz, LIM, ball)
    assert [c.name for c in hit.checks if not c.ok] == ["clearance deficit"]
    assert hit.clearances[0]["min_distance_m"] < 0.02


def test_the_s_column_check_takes_float_noise_of_the_positions_and_still_sees_a_real_error():
    from cobotplan.verification.checks import Motion, motion_of

    path = BSpline.line([0.75, 0.4, 0.35], [0.2, 0.2, 0.45])  # coordinates near 1: an ulp is ~1e-16 m
    tr = interpolate(path, profile_path(path, LIM))
    away = np.sign(tr.xyz[1] - tr.xyz[0])
    noisy = tr.xyz.copy()
    noisy[1] = np.nextafter(np.nextafter(noisy[1], noisy[1] + away), noisy[1] + 2 * away)  # 2 ulps further
    # the first chord is 1e-11 m: only the noise allowance covers 2 ulps there, not the relative one
    judged = verify_setpoints(tr.t, noisy, LIM, motion=motion_of(tr))
    arc = next(c for c in judged.checks if c.name == "s column: arc length of the positions")
    assert arc.ok, judged.failures()
    wrong = Motion(tr.s + np.where(tr.s > 0, 1e-9, 0.0), tr.v, tr.a, tr.j)  # a real error, far above the noise
    broken = verify_setpoints(tr.t, tr.xyz, LIM, motion=wrong)
    assert "s column: arc length of the positions" in {c.name for c in broken.checks if not c.ok}
