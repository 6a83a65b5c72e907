"""The YAML suite of degenerate geometry and limits (cases.yaml beside this file)."""
import json
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from cobotplan.cli import app
from cobotplan.output.files import read_table

CASES = yaml.safe_load((Path(__file__).parent / "cases.yaml").read_text())

BASE_CELL = {
    "name": "degenerate",
    "robot": {"base": [0.0, 0.0, 0.0], "min_distance": 0.2, "max_reach": 1.0},
    "safety_areas": [{"shape": "box", "name": "coworker", "min": [0.3, -0.5, 0.0], "max": [0.8, 0.08, 0.6],
                      "margin": 0.02}],
    "sequences": [{"name": "S", "safety_area": "coworker", "moves": []}],
    "optimizer": {"iterations": 50, "nelder_mead_evaluations": 100},
}


def _run(case, tmp_path):
    if "path" in case:
        (tmp_path / "path.csv").write_text(case["path"])
        args = ["profile", str(tmp_path / "path.csv"), "-o", str(tmp_path / "out.csv"), "--json"]
        if case.get("through"):
            args.append("--through")
        if "limits" in case:
            (tmp_path / "limits.yaml").write_text(yaml.safe_dump(case["limits"]))
            args += ["--limits", str(tmp_path / "limits.yaml")]
        return CliRunner().invoke(app, args), tmp_path / "out.csv"
    cell = dict(BASE_CELL, points=case["points"])
    cell["sequences"] = [dict(BASE_CELL["sequences"][0], moves=case["moves"])]
    (tmp_path / "cell.yaml").write_text(yaml.safe_dump(cell))
    res = CliRunner().invoke(app, ["optimize", str(tmp_path / "cell.yaml"), "-o", str(tmp_path / "out"),
                                   "--jobs", "1", "--no-figures", "--json"])
    return res, tmp_path / "out" / "trajectories" / "S1-2.csv"


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_case(case, tmp_path):
    res, trajectory = _run(case, tmp_path)
    expect = case["expect"]
    assert res.exit_code == expect["exit"], res.output
    if expect["exit"] == 2:
        lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
        assert len(lines) == 1 and expect["message"] in lines[0], res.stderr
        assert not trajectory.exists()
        return
    assert "Traceback" not in res.output
    data = read_table(trajectory, ("t", "x", "y", "z", "v"))
    if "duration_s" in expect:
        assert data["t"][-1] == pytest.approx(expect["duration_s"], abs=expect["tol"])
    if expect.get("stops_inside"):
        inner = data["v"][5:-5]
        assert inner.size and inner.min() < 1e-6 * inner.max()
    if "points" in case:
        summary = json.loads(res.stdout)
        assert summary["verification"]["passed"] and summary["all_feasible"]
