"""verify holds summary.json to the files beyond their names (issue 40, class 5): every move of the run is
there, every file is the one written, and the joints never jump between moves unreported."""
import json
import shutil
from types import SimpleNamespace

import numpy as np
import pytest
import yaml

from hardening.common import MINI, invoke, mini_cell
from tests.arm.common import ARM_MINI


def _failures(res) -> str:
    assert res.exit_code == 1, res.output
    return res.output


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("gaps")
    slow, fast = root / "slow", root / "fast"
    assert invoke("optimize", mini_cell(root, "slow.yaml"), "-o", slow, "--no-figures").exit_code == 0
    fast_cell = mini_cell(root, "fast.yaml", limits={"v_max": 0.2})
    assert invoke("optimize", fast_cell, "-o", fast, "--no-figures").exit_code == 0
    return slow, fast


def test_a_move_dropped_from_summary_and_disk_is_missed(runs, tmp_path):
    slow, _ = runs
    d = tmp_path / "d"
    shutil.copytree(slow, d)
    summary = json.loads((d / "summary.json").read_text())
    del summary["moves"]["S2-3"]
    (d / "summary.json").write_text(json.dumps(summary))
    for f in d.rglob("S2-3*"):
        f.unlink()
    assert "S2-3: a move of the run with no entry in summary.json" in _failures(invoke("verify", d))


def test_a_file_from_another_run_is_caught(runs, tmp_path):
    """Some files from a newer run, summary.json from the older (a killed run's half-written folder)."""
    slow, fast = runs
    d = tmp_path / "d"
    shutil.copytree(slow, d)
    shutil.copyfile(fast / "trajectories" / "S1-2.csv", d / "trajectories" / "S1-2.csv")
    out = _failures(invoke("verify", d))
    assert "S1-2.csv: not the file the run wrote" in out and "summary.json says" in out


def test_joints_replaced_by_another_valid_pose_are_caught_as_a_jump(tmp_path):
    from cobotplan.arm.poses import other_start_poses
    from cobotplan.model.cell import load_cell
    from cobotplan.output.files import file_sha256, read_table
    from cobotplan.output.report import write_joints_table
    from cobotplan.planning.arm.motion import follow_move

    cell_file = tmp_path / "arm.yaml"
    cell_file.write_text(yaml.safe_dump(ARM_MINI))
    out = tmp_path / "out"
    assert invoke("optimize", cell_file, "-o", out, "--no-figures").exit_code == 0
    assert invoke("verify", out).exit_code == 0
    cell = load_cell(cell_file)
    move = cell.moves[1]   # S2-3 starts where S1-2 ends: the chain joined them
    t = read_table(out / "trajectories" / "S2-3.csv", ("t", "x", "y", "z"))
    traj = SimpleNamespace(t=t["t"], xyz=np.column_stack([t["x"], t["y"], t["z"]]))
    for pose in other_start_poses(cell.arm, move.start, move.keepouts.shapes):
        motion = follow_move(move, traj, q_start=pose.joints, rest=pose.joints)
        if motion.report.ok:
            break
    else:
        pytest.skip("no other pose follows S2-3 here")
    joints = out / "joints" / "S2-3.csv"
    write_joints_table(joints, traj.t, motion.joints, cell.arm.joint_names)
    summary = json.loads((out / "summary.json").read_text())
    summary["moves"]["S2-3"]["joints_sha256"] = file_sha256(joints)   # its hash made to agree: only the jump tells
    (out / "summary.json").write_text(json.dumps(summary))
    assert "a jump summary.json does not report" in _failures(invoke("verify", out))


def test_a_run_of_some_moves_verifies(tmp_path):
    out = tmp_path / "out"
    assert invoke("optimize", mini_cell(tmp_path), "-o", out, "--no-figures", "--moves", "S1-2").exit_code == 0
    assert invoke("verify", out).exit_code == 0
    assert json.loads((out / "summary.json").read_text())["settings"]["moves"] == ["S1-2"]
    assert MINI["sequences"][0]["moves"][1]   # the cell has another move, not asked for
