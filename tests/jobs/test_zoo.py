"""On zoo cells, the optimum is never slower than any route the tool computes for a move: the manual
route, the straight line and RRT* + shortcut (compare --rrt), and every trajectory verifies."""
import csv
import json

import pytest
import yaml
from typer.testing import CliRunner

from cobotplan.cli import app

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("name", ["narrow_slot", "window_wall"])
def test_the_optimum_never_loses_to_a_baseline(tmp_path, name):
    cell = yaml.safe_load(open(f"configs/zoo/{name}.yaml"))
    cell["optimizer"] = {"iterations": 400, "nelder_mead_evaluations": 400}  # a small budget: the guarantee holds anyway
    cell["rrt"] = {"iterations": 3000}
    (tmp_path / "cell.yaml").write_text(yaml.safe_dump(cell))
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["compare", str(tmp_path / "cell.yaml"), "--rrt", "--results", str(out),
                                   "--no-figures", "--json"])
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout)
    assert summary["verification"]["passed"]
    rows = list(csv.DictReader(open(out / "compare" / "report.csv")))
    best = {r["move"]: float(r["time_s"]) for r in rows if r["method"] == "optimal"}
    for r in rows:
        if r["method"] != "optimal" and r["feasible"] == "true":
            assert best[r["move"]] <= float(r["time_s"]) + 1e-9, (r["move"], r["method"])
        assert float(r["time_s"]) >= float(r["lower_bound_s"]) * (1 - 1e-9) or r["time_s"] == "nan"


def test_a_turn_bound_move_comes_within_1pct_of_the_optimal_control_optimum(tmp_path):
    """narrow_slot's N1-2 turns a right angle in a 7 cm slot. At the default budget its optimum is within
    1 % of the independent optimum of the same limits (tests/ocp_reference.py), started from it."""
    from ocp_reference import Guess, best_of

    from cobotplan.model.cell import load_cell

    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["optimize", "configs/zoo/narrow_slot.yaml", "--moves", "N1-2", "-o", str(out),
                                   "--no-figures", "--json", "--no-timing"])
    assert res.exit_code == 0, res.output
    optimum = json.loads(res.stdout)["cycle_time_s"]
    cell = load_cell("configs/zoo/narrow_slot.yaml")
    reference = best_of(cell.moves[0], cell.config.bounds, [Guess.from_csv(out / "trajectories" / "N1-2.csv")])
    assert reference is not None
    assert optimum <= reference.time_s * 1.01
