"""kill -9 of optimize, progress display on: its children die with it, and a rerun takes the directory
over and resumes (issue 40, class 3)."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from support import SHORT_ARGS

pytestmark = pytest.mark.slow  # an end-to-end run, killed


def _descendants(pid: int) -> set[int]:
    children: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        children.setdefault(int(fields[1]), []).append(int(stat.parent.name))
    found, todo = set(), [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            found.add(child)
            todo.append(child)
    return found


def _alive(pids: set[int]) -> set[int]:
    alive = set()
    for pid in pids:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z":   # a zombie has exited
            alive.add(pid)
    return alive


def test_kill_9_takes_the_children_down_and_a_rerun_resumes(tmp_path):
    args = [a for a in SHORT_ARGS if a != "--json"]   # the live progress display on, as a user runs it
    cmd = [sys.executable, "-m", "cobotplan", "optimize", *args, "-o", str(tmp_path), "--jobs", "2"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    children: set[int] = set()
    while time.monotonic() < deadline and proc.poll() is None:
        children |= _descendants(proc.pid)
        if len(children) >= 3 and (tmp_path / ".cache").is_dir():   # the Manager and two workers at work
            break
        time.sleep(0.05)
    assert proc.poll() is None, "the run ended before it could be killed"
    children |= _descendants(proc.pid)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    deadline = time.monotonic() + 15
    while _alive(children) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not _alive(children), f"children left running: {sorted(_alive(children))}"
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    assert (tmp_path / "summary.json").is_file()
