import numpy as np
from typer.testing import CliRunner

from cobotplan.cli import app

runner = CliRunner()


def test_verify_passes_a_profile_and_catches_a_tampered_one(tmp_path):
    pts = np.linspace([0, 0, 0.2], [0.3, 0.1, 0.2], 8)
    path = tmp_path / "p.csv"
    path.write_text("x,y,z\n" + "\n".join(",".join(map(str, p)) for p in pts))
    out = tmp_path / "traj.csv"
    assert runner.invoke(app, ["profile", str(path), "-o", str(out)]).exit_code == 0
    # without a cell the end points and the clearance cannot be checked: said, and not a pass
    alone = runner.invoke(app, ["verify", str(out)])
    assert alone.exit_code == 1, alone.output
    assert "could not run" in alone.output and "FAIL" not in alone.output
    # twice as fast: the same positions at half the period break the speed limit
    lines = out.read_text().splitlines()
    rows = [lines[0]] + [",".join([str(float(r.split(",")[0]) / 2)] + r.split(",")[1:]) for r in lines[1:]]
    fast = tmp_path / "fast.csv"
    fast.write_text("\n".join(rows) + "\n")
    bad = runner.invoke(app, ["verify", str(fast)])
    assert bad.exit_code == 1 and "FAIL" in bad.output


def test_verify_missing_target(tmp_path):
    res = runner.invoke(app, ["verify", str(tmp_path / "none.csv")])
    assert res.exit_code == 2
