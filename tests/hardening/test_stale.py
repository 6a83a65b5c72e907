"""The report, the summary and the files on disk always agree: a rerun removes what it no longer writes."""
import json

from hardening.common import MINI, invoke, mini_cell, refused, tree

WALL = {"shape": "box", "name": "wall", "min": [-1.0, -1.0, 0.0], "max": [1.0, 1.0, 1.0], "margin": 0.0}


def _files(out):
    return {k for k, (is_dir, _, _) in tree(out).items() if not is_dir and not k.startswith(".cache")}


def test_a_rerun_removes_the_files_of_moves_it_no_longer_writes_and_says_so(tmp_path):
    out = tmp_path / "out"
    cell = mini_cell(tmp_path)
    assert invoke("optimize", cell, "-o", out).exit_code == 0
    assert {"trajectories/S1-2.csv", "trajectories/S2-3.csv", "figures/S2-3_kinematics.png"} <= _files(out)
    user_file = out / "trajectories" / "my_notes.txt"
    user_file.write_text("mine")
    res = invoke("optimize", cell, "-o", out, "--moves", "S1-2")
    assert res.exit_code == 0
    assert "removed" in res.stderr and "trajectories/S2-3.csv" in res.stderr
    files = _files(out)
    assert not any("S2-3" in f for f in files), files
    assert "trajectories/S1-2.csv" in files and user_file.read_text() == "mine"
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["moves"]) == {"S1-2"}
    assert invoke("verify", out).exit_code == 0  # the directory agrees with its summary


def test_a_move_that_became_infeasible_loses_its_old_trajectory(tmp_path):
    out = tmp_path / "out"
    assert invoke("optimize", mini_cell(tmp_path), "-o", out, "--no-figures").exit_code == 0
    # the same cell with a wall across the search space between the points (they stay clear of it)
    blocked = mini_cell(tmp_path, "blocked.yaml", obstacles=[dict(WALL, min=[0.2, -1.0, 0.0], max=[0.3, 1.0, 1.0])],
                        bounds={"x": [-1, 1], "y": [-1, 1], "z": [0.25, 0.35]},
                        optimizer=dict(MINI["optimizer"], iterations=5))
    res = invoke("optimize", blocked, "-o", out, "--no-figures")
    summary = json.loads((out / "summary.json").read_text())
    infeasible = [m for m, s in summary["moves"].items() if not s["feasible"]]
    assert res.exit_code == 1 and infeasible
    for move in infeasible:
        assert summary["moves"][move]["trajectory"] is None
        assert not (out / "trajectories" / f"{move}.csv").exists()
        assert not (out / "control_points" / f"{move}.csv").exists()


def test_a_refused_run_leaves_no_folder(tmp_path):
    out = tmp_path / "new" / "out"
    refused(invoke("optimize", mini_cell(tmp_path, name="../x"), "-o", out))
    assert not (tmp_path / "new").exists()
