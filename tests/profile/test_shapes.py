"""Profile shapes (Table 3): rectangular, trapezoidal and S-curve on the same path."""
import numpy as np
import pytest
from typer.testing import CliRunner

from cobotplan.cli import app
from cobotplan.profile.limits import Limits
from cobotplan.path.bspline import BSpline
from cobotplan.profile.shapes import ProfileShape, honoured_limits, motion_indicators, shaped_trajectory
from cobotplan.verification.checks import verify_setpoints

LIM = Limits()
CURVED = BSpline.through(np.array([[0, 0, 0], [0.2, 0.1, 0], [0.4, 0, 0.1]], dtype=float))


@pytest.mark.parametrize("shape, expected", [
    (ProfileShape.RECTANGULAR, 0.4601 / 0.1),                 # L / v_max
    (ProfileShape.TRAPEZOIDAL, 0.4601 / 0.1 + 0.1 / 0.1),     # L / v_max + v_max / a_max
    (ProfileShape.SCURVE, 6.268),                             # the paper's A1-2
])
def test_straight_line_closed_forms(shape, expected):
    line = BSpline.line([0, 0, 0], [0.4601, 0, 0])
    assert shaped_trajectory(line, LIM, shape).duration == pytest.approx(expected, abs=1.1e-3)


def test_less_limited_shapes_are_faster_and_rougher():
    trs = {s: shaped_trajectory(CURVED, LIM, s) for s in ProfileShape}
    assert trs[ProfileShape.RECTANGULAR].duration < trs[ProfileShape.TRAPEZOIDAL].duration \
        < trs[ProfileShape.SCURVE].duration
    ind = {s: motion_indicators(tr) for s, tr in trs.items()}
    for key in ("max_acc_mm_s2", "max_jerk_mm_s3", "S_acc_mm_s2"):
        assert ind[ProfileShape.RECTANGULAR][key] > ind[ProfileShape.TRAPEZOIDAL][key] > ind[ProfileShape.SCURVE][key]
    assert ind[ProfileShape.SCURVE]["max_jerk_mm_s3"] <= 1e3 * LIM.j_max * 1.02


@pytest.mark.parametrize("shape", list(ProfileShape))
def test_each_shape_keeps_the_limits_it_promises(shape):
    tr = shaped_trajectory(CURVED, LIM, shape)
    rep = verify_setpoints(tr.t, tr.xyz, honoured_limits(shape, LIM), start=CURVED.start, end=CURVED.end)
    assert rep.ok, rep.failures()


def test_cli_shape(tmp_path):
    (tmp_path / "p.csv").write_text("x,y,z\n0,0,0\n0.2,0.1,0\n0.4,0,0.1\n")
    res = CliRunner().invoke(app, ["profile", str(tmp_path / "p.csv"), "--through", "--shape", "trapezoidal",
                                   "-o", str(tmp_path / "o.csv"), "--json"])
    assert res.exit_code == 0 and '"shape": "trapezoidal"' in res.stdout
    res = CliRunner().invoke(app, ["profile", str(tmp_path / "p.csv"), "--shape", "sine"])
    assert res.exit_code == 2 and "--shape" in res.stderr
