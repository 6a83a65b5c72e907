"""A run killed with SIGKILL part-way, then started again, finishes with the same results."""
import pytest
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from cobotplan.batch.codec import loads
from support import BATCH_ARGS, SHORT_ARGS, SHORT_MOVES, move_files, result_files

pytestmark = pytest.mark.slow  # end-to-end runs: `pytest -m "not slow"` skips them

N_MOVES = len(SHORT_MOVES.split(","))


def _start(out):
    return subprocess.Popen([sys.executable, "-m", "cobotplan", "optimize", *SHORT_ARGS, "-o", str(out),
                             "--jobs", "2"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)


def _kill_when(proc, predicate, timeout=120.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and proc.poll() is None:
        if predicate():
            os.killpg(proc.pid, signal.SIGKILL)  # the run and its worker processes, without warning
            proc.wait()
            return True
        time.sleep(0.01)
    return False


def test_killed_run_resumes_to_identical_results(batch_runs, tmp_path):
    cache = tmp_path / ".cache"
    entries = lambda: list(cache.glob("*.npz")) if cache.is_dir() else []
    proc = _start(tmp_path)
    assert _kill_when(proc, lambda: len(entries()) >= 1), "the run ended before it could be killed"
    finished = entries()
    assert 1 <= len(finished) < N_MOVES  # killed part-way: some moves done, some not
    for p in finished:  # what was written is whole: atomic writes only
        assert loads(p.read_bytes())[1].move
    assert not (tmp_path / "report.csv").exists()
    stamps = {p.name: p.stat().st_mtime_ns for p in finished}

    res = subprocess.run([sys.executable, "-m", "cobotplan", "optimize", *SHORT_ARGS, "-o", str(tmp_path),
                          "--jobs", "2"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-2000:]
    assert {p.name: p.stat().st_mtime_ns for p in finished} == stamps  # finished moves were not recomputed
    assert len(entries()) == N_MOVES
    assert not list(tmp_path.rglob("*.tmp"))  # no partial files left
    assert move_files(tmp_path) == move_files(batch_runs["2"])


def test_stale_temporaries_of_a_killed_write_are_swept(batch_runs, tmp_path):
    import shutil

    from cobotplan.output.files import TEMP_MARKER, TEMP_SUFFIX

    shutil.copytree(batch_runs["2"], tmp_path / "r")
    gone = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    pid = int(gone.stdout)  # a writer that no longer runs
    junk = [tmp_path / "r" / "trajectories" / f".A2-3.csv{TEMP_MARKER}{pid}-abc123{TEMP_SUFFIX}",
            tmp_path / "r" / ".cache" / f".x.npz{TEMP_MARKER}{pid}-q{TEMP_SUFFIX}"]
    for j in junk:
        j.write_text("half a fi")
    res = subprocess.run([sys.executable, "-m", "cobotplan", "optimize", *BATCH_ARGS, "-o", str(tmp_path / "r")],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-2000:]
    assert not any(j.exists() for j in junk)
    assert result_files(tmp_path / "r") == result_files(batch_runs["2"])


def _children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def test_a_local_worker_killed_mid_move_loses_nothing(batch_runs, tmp_path):
    """loky: the batch call breaks, finished moves are kept, the rest run again: same results."""
    from cobotplan.batch.runners import LocalRunner
    from cobotplan.model.cell import load_cell
    from cobotplan.jobs.optimize import BatchOptions, optimise_cells

    killed = []

    class KillOnFirstProgress:
        def started(self, tasks, cached):
            pass

        def progress(self, *msg):
            if not killed:
                workers = [p for p in _children(os.getpid())
                           if b"popen_loky" in Path(f"/proc/{p}/cmdline").read_bytes()]  # not the resource tracker
                if workers:
                    os.kill(workers[0], signal.SIGKILL)
                    killed.append(workers[0])

        def finished(self, task, plan):
            pass

    options = BatchOptions(seed=11, iterations=1500, moves=tuple(SHORT_MOVES.split(",")), timing=False,
                           figures=False)
    runs = optimise_cells([(load_cell("configs/paper_cell.yaml"), tmp_path)], LocalRunner(2), options,
                          KillOnFirstProgress())
    assert killed
    assert runs[0].ok
    assert move_files(tmp_path) == move_files(batch_runs["2"])
