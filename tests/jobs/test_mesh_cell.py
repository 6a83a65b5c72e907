"""configs/mesh_cell.yaml: a CAD conveyor the tool must go over, with the Gen3 following every move."""
import json

import pytest
import yaml
from typer.testing import CliRunner

from cobotplan.cli import app

pytestmark = pytest.mark.slow


def test_the_mesh_cell_is_checked_and_optimised_round_its_conveyor(tmp_path):
    res = CliRunner().invoke(app, ["check", "configs/mesh_cell.yaml", "--json"])
    assert res.exit_code == 0, res.output
    found = json.loads(res.stdout)
    (mesh,) = found["meshes"]
    assert mesh["name"] == "conveyor" and mesh["triangles"] == 10324 and mesh["watertight"]
    assert mesh["grid_bound_m"] > 0 and all(n > 2 for n in mesh["grid_nodes"])
    over = next(m for m in found["moves"] if m["move"] == "M2-3")
    assert "conveyor" in over["straight_blocked_by"] and not over["manual_blocked_by"]
    cell = yaml.safe_load(open("configs/mesh_cell.yaml"))
    cell["optimizer"] = {"seed": 1, "iterations": 400, "nelder_mead_evaluations": 400}
    cell["obstacles"][0]["file"] = "parts/conveyor.stl"
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "conveyor.stl").write_bytes(open("configs/parts/conveyor.stl", "rb").read())
    (tmp_path / "cell.yaml").write_text(yaml.safe_dump(cell))
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["optimize", str(tmp_path / "cell.yaml"), "-o", str(out), "--no-figures", "--json"])
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout)
    assert summary["verification"]["passed"]
    m = summary["moves"]["M2-3"]
    assert m["feasible"] and m["time_s"] < m["manual_time_s"]
