"""verify passes only what a controller could follow: every tampering of a results directory fails it."""
import json
import shutil

import numpy as np
import pytest

from cobotplan.profile.setpoints import COLUMNS
from hardening.common import invoke, mini_cell, refused

MOVE = "S1-2"


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    base = tmp_path_factory.mktemp("verify")
    cell = mini_cell(base)
    out = base / "out"
    assert invoke("optimize", cell, "-o", out, "--no-figures").exit_code == 0
    return cell, out


@pytest.fixture
def copy(results, tmp_path):
    cell, out = results
    shutil.copytree(out, tmp_path / "r")
    return cell, tmp_path / "r"


def _table(path):
    return np.loadtxt(path, delimiter=",", skiprows=1)


def _write(path, rows):
    path.write_text(",".join(COLUMNS) + "\n" + "\n".join(",".join(format(x, ".17g") for x in r) for r in rows) + "\n")


def test_the_untouched_directory_passes_with_and_without_cell(copy):
    cell, out = copy
    assert invoke("verify", out).exit_code == 0            # the cell found through summary.json
    assert invoke("verify", out, "--cell", cell).exit_code == 0


def _doubled(rows):
    twice = np.repeat(rows, 2, axis=0)
    twice[:, 0] = np.arange(twice.shape[0]) * (rows[1, 0] - rows[0, 0])
    return twice


def _t_shifted(rows):
    rows = rows.copy()
    rows[:, 0] += 5.0
    return rows


def _column(name, fn):
    k = COLUMNS.index(name)

    def change(rows):
        rows = rows.copy()
        rows[:, k] = fn(rows[:, k])
        return rows
    return change


def _moved(fn):
    def change(rows):
        rows = rows.copy()
        rows[:, 1:4] = fn(rows[:, 1:4])
        return rows
    return change


TAMPERINGS = {
    "every row doubled and retimed": _doubled,
    "cut off while moving": lambda r: r[: r.shape[0] // 2],
    "first row deleted": lambda r: r[1:],
    "last row deleted": lambda r: r[:-1],
    "t shifted by 5 s": _t_shifted,
    "v column nonsense": _column("v", lambda v: v[::-1].copy() * 0.5),
    "a column zero": _column("a", lambda a: np.zeros_like(a)),
    "j column nonsense": _column("j", lambda j: 10 * j + 1.0),
    "s column scaled": _column("s", lambda s: 1.01 * s),
    "mirrored": _moved(lambda p: p * np.array([1.0, -1.0, 1.0])),
    "translated": _moved(lambda p: p + np.array([0.01, 0.0, 0.0])),
    "reversed": lambda r: np.column_stack([r[:, 0], r[::-1, 1:4], r[:, 4:]]),
}


@pytest.mark.parametrize("how", TAMPERINGS)
def test_a_tampered_trajectory_fails_even_without_cell(copy, how):
    _, out = copy
    f = out / "trajectories" / f"{MOVE}.csv"
    _write(f, TAMPERINGS[how](_table(f)))
    res = invoke("verify", out)
    assert res.exit_code == 1 and "FAIL" in res.output, res.output


def test_another_moves_file_fails(copy):
    _, out = copy
    shutil.copy(out / "trajectories" / "S2-3.csv", out / "trajectories" / f"{MOVE}.csv")
    assert invoke("verify", out).exit_code == 1


def test_a_deleted_or_added_trajectory_fails(copy):
    _, out = copy
    (out / "trajectories" / f"{MOVE}.csv").unlink()
    res = invoke("verify", out)
    assert res.exit_code == 1 and "listed in summary.json but missing" in res.stderr
    shutil.copy(out / "trajectories" / "S2-3.csv", out / "trajectories" / "S9-9.csv")
    assert "not listed in summary.json" in invoke("verify", out).stderr


def test_without_a_cell_the_skipped_checks_are_named_and_fail(copy, tmp_path):
    cell, out = copy
    summary = json.loads((out / "summary.json").read_text())
    moved = tmp_path / "elsewhere.yaml"
    shutil.move(summary["cell_file"], moved)
    try:
        res = invoke("verify", out)
        assert res.exit_code == 1 and "not checked" in res.stderr and "is gone" in res.stderr
        single = invoke("verify", out / "trajectories" / f"{MOVE}.csv")
        assert single.exit_code == 1 and "clearance" in single.stderr
    finally:
        shutil.move(moved, summary["cell_file"])


def test_a_changed_cell_is_not_trusted(copy, tmp_path):
    cell, out = copy
    original = cell.read_text()
    try:
        cell.write_text(original.replace("iterations: 20", "iterations: 21"))
        res = invoke("verify", out)
        assert res.exit_code == 1 and "changed since the run" in res.stderr
    finally:
        cell.write_text(original)


def test_cell_and_limits_together_are_refused(copy, tmp_path):
    cell, out = copy
    limits = tmp_path / "limits.yaml"
    limits.write_text("v_max: 0.2\n")
    refused(invoke("verify", out, "--cell", cell, "--limits", limits), "--limits", "only without --cell")
