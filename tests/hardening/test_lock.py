"""One run at a time per results directory: a second is refused with the holder's pid."""
import subprocess
import sys

import pytest

from cobotplan.output.results_dir import LOCK_NAME
from hardening.common import invoke, mini_cell, refused

HOLD = ("import fcntl, os, sys, time\n"
        "fd = os.open(sys.argv[1], os.O_RDWR | os.O_CREAT)\n"
        "fcntl.flock(fd, fcntl.LOCK_EX)\n"
        "os.pwrite(fd, str(os.getpid()).encode(), 0)\n"
        "print('held', flush=True)\n"
        "time.sleep(60)\n")


@pytest.fixture
def held(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    proc = subprocess.Popen([sys.executable, "-c", HOLD, str(out / LOCK_NAME)], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "held"
    yield out, proc.pid
    proc.kill()
    proc.wait()


def test_a_second_run_into_a_held_directory_is_refused_with_the_holder(tmp_path, held):
    out, pid = held
    cell = mini_cell(tmp_path)
    refused(invoke("optimize", cell, "-o", out, "--no-figures"), "in use by another cobotplan run", str(pid))
    refused(invoke("compare", cell, "--results", out, "--no-figures"), str(pid))
    assert sorted(p.name for p in out.iterdir()) == [LOCK_NAME]  # nothing written beside it


@pytest.mark.slow
def test_two_concurrent_runs_never_crash(tmp_path):
    cell = mini_cell(tmp_path)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "cobotplan", "optimize", str(cell), "-o", str(out), "--no-figures"]
    procs = [subprocess.Popen(cmd + ["--seed", str(k)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
             for k in (1, 2)]
    results = [(p.wait(), p.stderr.read()) for p in procs]
    for code, err in results:
        assert "Traceback" not in err
        assert code == 0 or (code == 2 and "in use by another cobotplan run" in err and len(err.splitlines()) == 1)
    assert any(code == 0 for code, _ in results)
