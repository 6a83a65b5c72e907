"""The dask backend on a real dask.distributed LocalCluster (loopback, 2 worker processes)."""
import os
import signal
import subprocess
import sys
import threading
from pathlib import Path

import pytest
from typer.testing import CliRunner

from cobotplan.cli import app
from support import SHORT_ARGS, SHORT_MOVES, move_files

pytestmark = pytest.mark.slow  # end-to-end runs: `pytest -m "not slow"` skips them

distributed = pytest.importorskip("distributed")


class Cluster:
    def __init__(self, address):
        self.scheduler_address = address


@pytest.fixture(scope="module")
def cluster():
    proc = subprocess.Popen([sys.executable, str(Path(__file__).with_name("dask_cluster.py"))],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        address = proc.stdout.readline().strip()
        assert address.startswith("tcp://127.0.0.1:"), address
        yield Cluster(address)
    finally:
        proc.stdin.close()
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()


def test_same_results_as_the_local_backend(cluster, batch_runs, tmp_path):
    res = CliRunner().invoke(app, ["optimize", *SHORT_ARGS, "-o", str(tmp_path), "--backend", "dask",
                                   "--scheduler", cluster.scheduler_address])
    assert res.exit_code == 0, res.output
    assert move_files(tmp_path) == move_files(batch_runs["2"])


def test_scheduler_from_the_environment(cluster, tmp_path, monkeypatch):
    monkeypatch.setenv("DASK_SCHEDULER_ADDRESS", cluster.scheduler_address)
    res = CliRunner().invoke(app, ["optimize", "configs/paper_cell.yaml", "--moves", "A5-6", "-o", str(tmp_path),
                                   "--backend", "dask", "--no-figures", "--json"])
    assert res.exit_code == 0, res.output


class Recorder:
    """A batch view that records progress messages (and can act on the first one)."""

    def __init__(self, on_first=None):
        self.messages, self.done, self.on_first = [], [], on_first

    def started(self, tasks, cached):
        pass

    def progress(self, label, stage, nit, total, best, feasible):
        self.messages.append((label, stage, nit))
        if self.on_first and len(self.messages) == 1:
            self.on_first()

    def finished(self, task, plan):
        self.done.append(task.move.name)


def _options():
    from cobotplan.jobs.optimize import BatchOptions

    return BatchOptions(seed=11, iterations=1500, moves=tuple(SHORT_MOVES.split(",")), timing=False, figures=False)


def test_progress_arrives_from_the_workers(cluster, tmp_path):
    from cobotplan.batch.runners import DaskRunner
    from cobotplan.model.cell import load_cell
    from cobotplan.jobs.optimize import optimise_cells

    view = Recorder()
    runs = optimise_cells([(load_cell("configs/paper_cell.yaml"), tmp_path)], DaskRunner(cluster.scheduler_address),
                          _options(), view)
    assert runs[0].ok
    stages = {stage for _, stage, _ in view.messages}
    assert "search" in stages and any(nit >= 200 for _, _, nit in view.messages)


def test_a_worker_killed_mid_move_loses_nothing(cluster, batch_runs, tmp_path):
    from cobotplan.batch.runners import DaskRunner
    from cobotplan.model.cell import load_cell
    from cobotplan.jobs.optimize import optimise_cells

    client = distributed.Client(cluster.scheduler_address)
    pids = list(client.run(os.getpid).values())
    killed = []

    def kill_a_worker():  # a move is running on a worker now: kill one of them without warning
        os.kill(pids[0], signal.SIGKILL)
        killed.append(pids[0])

    view = Recorder(on_first=lambda: threading.Thread(target=kill_a_worker).start())
    runs = optimise_cells([(load_cell("configs/paper_cell.yaml"), tmp_path)], DaskRunner(cluster.scheduler_address),
                          _options(), view)
    client.close()
    assert killed
    assert runs[0].ok and sorted(view.done) == sorted(SHORT_MOVES.split(","))
    assert move_files(tmp_path) == move_files(batch_runs["2"])  # rescheduled moves: the same results


def test_no_scheduler_is_bad_input(monkeypatch):
    monkeypatch.delenv("DASK_SCHEDULER_ADDRESS", raising=False)
    res = CliRunner().invoke(app, ["optimize", "configs/paper_cell.yaml", "--backend", "dask"])
    assert res.exit_code == 2 and "--scheduler" in res.stderr


def test_unreachable_scheduler_is_bad_input(tmp_path):
    res = CliRunner().invoke(app, ["optimize", "configs/paper_cell.yaml", "--moves", "A5-6", "-o", str(tmp_path),
                                   "--backend", "dask", "--scheduler", "tcp://127.0.0.1:9",
                                   "--scheduler-timeout", "1"])
    assert res.exit_code == 2 and "--scheduler" in res.stderr
    assert not (tmp_path / "report.csv").exists()
