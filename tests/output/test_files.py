"""Atomic writes and lossless tables."""
import numpy as np
import pytest

from cobotplan.output.files import read_table, table_csv, write_atomic
from cobotplan.output.report import rows_csv
from cobotplan.output.summary import ReportRow


def test_table_round_trip_is_lossless(tmp_path):
    rows = np.random.default_rng(1).normal(size=(20, 3)) * 1e-3
    write_atomic(tmp_path / "t.csv", table_csv(("x", "y", "z"), rows))
    back = read_table(tmp_path / "t.csv", ("x", "y", "z"))
    assert np.array_equal(np.column_stack([back["x"], back["y"], back["z"]]), rows)


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "r.txt"
    write_atomic(target, "old\n")


    with pytest.raises(TypeError):
        write_atomic(target, object())  # not text: fails inside the write
    assert target.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.txt"]


def test_report_cells_with_commas_are_quoted():
    row = ReportRow(move="A,1", method="optimal", time_s=1.0, length_m=0.5, smoothness_deg=0.0,
                    min_clearance_m=0.01, evaluations=3, wall_s=None, outcome="x, y")
    text = rows_csv(("move", "time_s", "wall_s", "outcome"), [row])
    assert text.splitlines()[1] == '"A,1",1,,"x, y"'
