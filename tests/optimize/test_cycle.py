"""End-to-end optimisation on the paper cell with a small budget (the full budget runs in `make run`)."""
import json

import numpy as np
import pytest
from typer.testing import CliRunner

from cobotplan.cell import load_cell
from cobotplan.cli import app
from cobotplan.io import read_table
from cobotplan.verify import verify_setpoints

STRAIGHT_TIME = {"A1-2": 6.268, "A5-6": 2.775}
MOVES = "A1-2,A2-3,A5-6,B4-5"
ITER = "150"


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = {}
    for jobs in ("1", "2"):
        d = tmp_path_factory.mktemp(f"jobs{jobs}")
        res = CliRunner().invoke(app, ["optimize", "configs/paper_cell.yaml", "-o", str(d), "--jobs", jobs,
                                       "--iterations", ITER, "--moves", MOVES, "--seed", "7", "--json",
                                       "--no-figures"])
        out[jobs] = (res, d)
    return out


def test_exit_code_and_summary(runs):
    res, d = runs["1"]
    assert res.exit_code == 0, res.output
    summary = json.loads((d / "summary.json").read_text())
    assert summary["all_feasible"]
    assert set(summary["moves"]) == set(MOVES.split(","))
    for name, t in STRAIGHT_TIME.items():
        assert summary["moves"][name]["time_s"] == pytest.approx(t, abs=1e-3)
    # blocked moves beat their manual route by not stopping at waypoints
    for name in ("A2-3", "B4-5"):
        m = summary["moves"][name]
        assert m["time_s"] < m["manual_time_s"]


def test_every_written_trajectory_passes_the_verifier(runs):
    _, d = runs["1"]
    cell = load_cell("configs/paper_cell.yaml")
    for move in cell.moves:
        if move.name not in MOVES.split(","):
            continue
        t = read_table(d / "trajectories" / f"{move.name}.csv", ("t", "x", "y", "z"))
        xyz = np.column_stack([t["x"], t["y"], t["z"]])
        rep = verify_setpoints(t["t"], xyz, move.limits, move.keepouts, move.start, move.end)
        assert rep.ok, (move.name, rep.failures())


def test_same_seed_same_results_whatever_jobs(runs):
    (_, d1), (_, d2) = runs["1"], runs["2"]
    assert (d1 / "report.csv").read_text().split("\n")[0] == (d2 / "report.csv").read_text().split("\n")[0]
    strip = lambda text: [",".join(r.split(",")[:-1]) for r in text.splitlines()]  # wall_s differs
    assert strip((d1 / "report.csv").read_text()) == strip((d2 / "report.csv").read_text())
    for f in sorted((d1 / "trajectories").glob("*.csv")):
        assert f.read_bytes() == (d2 / "trajectories" / f.name).read_bytes()


def test_unknown_move_is_bad_input():
    res = CliRunner().invoke(app, ["optimize", "configs/paper_cell.yaml", "--moves", "A9-10"])
    assert res.exit_code == 2 and "--moves" in res.output
