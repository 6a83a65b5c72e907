import json

import numpy as np
import pytest
from typer.testing import CliRunner

from cobotplan.cli import app

runner = CliRunner()


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text) if isinstance(text, str) else p.write_bytes(text)
    return p


def straight_csv(tmp_path, length):
    pts = np.linspace([0, 0, 0.2], [length, 0, 0.2], 8)
    return write(tmp_path, "path.csv", "x,y,z\n" + "\n".join(",".join(map(str, p)) for p in pts))


def test_profile_json_and_csv(tmp_path):
    out = tmp_path / "out.csv"
    res = runner.invoke(app, ["profile", str(straight_csv(tmp_path, 0.4601)), "-o", str(out), "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["duration_s"] == pytest.approx(6.268, abs=1e-3)
    assert data["length_m"] == pytest.approx(0.4601, abs=1e-9)
    lines = out.read_text().splitlines()
    assert lines[0] == "t,x,y,z,s,v,a,j"
    last = np.array(lines[-1].split(","), dtype=float)
    np.testing.assert_allclose(last[1:4], [0.4601, 0, 0.2], atol=1e-12)


def test_profile_through_waypoints_and_plot(tmp_path):
    csv = write(tmp_path, "wp.csv", "x,y,z\n0,0,0\n0.2,0.1,0\n0.4,0,0.1\n")
    png = tmp_path / "fig.png"
    res = runner.invoke(app, ["profile", str(csv), "--through", "--plot", str(png), "--v-max", "0.2"])
    assert res.exit_code == 0, res.output
    assert png.stat().st_size > 1000


def test_limits_file(tmp_path):
    lim = write(tmp_path, "lim.yaml", "v_max: 0.05\na_max: 0.1\n")
    res = runner.invoke(app, ["profile", str(straight_csv(tmp_path, 0.5)), "--limits", str(lim), "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["peak_v_m_s"] <= 0.05 * (1 + 1e-9)


BAD = {
    "empty": ("", None),
    "no xyz": ("a,b,c\n1,2,3\n", "missing column"),
    "too few": ("x,y,z\n0,0,0\n1,0,0\n2,0,0\n", "at least 4"),
    "nan": ("x,y,z\n0,0,0\n1,nan,0\n2,0,0\n3,0,0\n", "finite"),
    "inf": ("x,y,z\n0,0,0\n1,inf,0\n2,0,0\n3,0,0\n", "finite"),
    "coincident": ("x,y,z\n0,0,0\n1,0,0\n1,0,0\n3,0,0\n", "coincide"),
    "zero length": ("x,y,z\n0,0,0\n0,0,0\n0,0,0\n0,0,0\n", "coincide"),
    "text": ("x,y,z\n0,0,zero\n", "numbers"),
    "binary": (b"\x00\xff\xfe\x89PNG", None),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_path_files(tmp_path, case):
    text, needle = BAD[case]
    out = tmp_path / "out.csv"
    res = runner.invoke(app, ["profile", str(write(tmp_path, "bad.csv", text)), "-o", str(out)])
    assert res.exit_code == 2
    lines = [ln for ln in res.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:"), res.output
    assert "Traceback" not in res.output
    if needle:
        assert needle in lines[0]
    assert not out.exists()


@pytest.mark.parametrize("flag, value", [("--v-max", "0"), ("--a-max", "-1"), ("--j-max", "nan"), ("--dt", "0")])
def test_non_positive_limits(tmp_path, flag, value):
    res = runner.invoke(app, ["profile", str(straight_csv(tmp_path, 0.3)), flag, value])
    assert res.exit_code == 2
    assert flag.strip("-").replace("-", "_") in res.output


def test_missing_file(tmp_path):
    res = runner.invoke(app, ["profile", str(tmp_path / "nope.csv")])
    assert res.exit_code == 2 and "no such file" in res.output
