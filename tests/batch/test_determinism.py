"""Same seed, same bytes: across --jobs values and runs (batch_runs: two fresh runs, each in its own process
pool, with --jobs 1 and 2), backends (test_dask.py) and a resume (test_resume.py)."""
import pytest
from support import result_files

pytestmark = pytest.mark.slow  # end-to-end runs: `pytest -m "not slow"` skips them


def test_byte_identical_across_jobs(batch_runs):
    one, two = result_files(batch_runs["1"]), result_files(batch_runs["2"])
    assert set(one) == set(two)
    assert any(name.startswith("trajectories/") for name in one)
    for name in one:
        assert one[name] == two[name], name


def test_cache_reused_and_force_recomputes(batch_runs, tmp_path):
    import shutil

    from typer.testing import CliRunner

    from cobotplan.cli import app
    from support import BATCH_ARGS

    shutil.copytree(batch_runs["1"], tmp_path / "r")
    cache = sorted((tmp_path / "r" / ".cache").glob("*.npz"))
    assert len(cache) == 5
    stamps = {p.name: p.stat().st_mtime_ns for p in cache}
    res = CliRunner().invoke(app, ["optimize", *BATCH_ARGS, "-o", str(tmp_path / "r"), "--moves", "A1-2,A2-3"])
    assert res.exit_code == 0
    assert {p.name: p.stat().st_mtime_ns for p in cache} == stamps  # nothing recomputed
    res = CliRunner().invoke(app, ["optimize", *BATCH_ARGS, "-o", str(tmp_path / "r"), "--moves", "A1-2", "--force"])
    assert res.exit_code == 0
    changed = [p.name for p in cache if p.stat().st_mtime_ns != stamps[p.name]]
    assert len(changed) == 1  # only A1-2 was recomputed and stored again
