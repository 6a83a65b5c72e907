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


def _listener(answer: bytes | None):
    """A loopback port that accepts connections and stays silent (answer None) or answers garbage."""
    import socket

    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(8)
    accepted = []

    def serve():
        while True:
            try:
                conn, _ = server.accept()
            except OSError:
                return
            accepted.append(conn)
            if answer is not None:
                try:
                    conn.sendall(answer)
                except OSError:
                    pass

    threading.Thread(target=serve, daemon=True).start()
    return server, accepted


@pytest.mark.parametrize("answer", [None, b"HTTP/1.1 200 OK\r\n\r\n" + b"\xff" * 64], ids=["silent", "garbage"])
def test_a_port_that_is_no_scheduler_is_bad_input_within_the_timeout(tmp_path, answer):
    """A port that accepts and never answers hung past 150 s; one that answers garbage had dask read a frame
    length of 3 EiB. Both: one line naming the address, exit 2, within the timeout."""
    import time

    server, accepted = _listener(answer)
    address = f"tcp://127.0.0.1:{server.getsockname()[1]}"
    started = time.monotonic()
    try:
        res = CliRunner().invoke(app, ["optimize", "configs/paper_cell.yaml", "--moves", "A5-6", "-o", str(tmp_path / "o"),
                                       "--backend", "dask", "--scheduler", address, "--scheduler-timeout", "2"])
    finally:
        server.close()
    took = time.monotonic() - started
    assert res.exit_code == 2 and address in res.stderr and "Traceback" not in res.output, res.output
    assert len([ln for ln in res.stderr.splitlines() if ln.strip()]) == 1, res.stderr
    # it did connect, and gave up: within the 2 s timeout and its grace, imports and cell loading aside
    # (a busy machine can take seconds over them); before, it hung past 150 s
    assert accepted and took < 30, took
    assert not (tmp_path / "o").exists()
