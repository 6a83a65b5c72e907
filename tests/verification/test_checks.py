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
