"""Helpers shared by the test packages (tests/ is on pytest's pythonpath)."""
import pytest


# One small batch shared by the determinism and kill-and-resume tests: straight and blocked moves.
BATCH_MOVES = "A1-2,A2-3,A6-7,B4-5,B6-7"
BATCH_ARGS = ["configs/paper_cell.yaml", "--moves", BATCH_MOVES, "--iterations", "1500", "--seed", "11",
              "--no-timing", "--no-figures", "--json"]


def result_files(root) -> dict:
    """Every result file under root (not the cache), as bytes, by relative path."""
    from pathlib import Path

    root = Path(root)
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*"))
            if p.is_file() and ".cache" not in p.parts}


@pytest.fixture(scope="session")
def batch_runs(tmp_path_factory):
    """The batch run uninterrupted with --jobs 1 and --jobs 2."""
    from typer.testing import CliRunner

    from cobotplan.cli import app

    out = {}
    for jobs in ("1", "2"):
        d = tmp_path_factory.mktemp(f"batch-jobs{jobs}")
        res = CliRunner().invoke(app, ["optimize", *BATCH_ARGS, "-o", str(d), "--jobs", jobs])
        assert res.exit_code == 0, res.output
        out[jobs] = d
    return out
