"""The start-of-run sweep removes only cobotplan's own temporaries whose writer is gone."""
import os
import subprocess
import sys

from cobotplan.output.files import TEMP_MARKER, TEMP_SUFFIX, sweep_temporaries, write_atomic
from cobotplan.output.results_dir import results_lock


def _dead_pid() -> int:
    proc = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    return int(proc.stdout)


def test_only_marked_files_of_dead_writers_are_swept(tmp_path):
    (tmp_path / "sub").mkdir()
    mine = tmp_path / ".notes.tmp"                        # the user's own file
    other = tmp_path / "sub" / ".x.csv.abc.tmp"           # another tool's temporary
    dead = tmp_path / "sub" / f".a.csv{TEMP_MARKER}{_dead_pid()}-q1{TEMP_SUFFIX}"
    sleeper = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        live = tmp_path / f".b.csv{TEMP_MARKER}{sleeper.pid}-q2{TEMP_SUFFIX}"  # a concurrent writer's
        for f in (mine, other, dead, live):
            f.write_text("partial")
        assert sweep_temporaries(tmp_path) == 1
        assert not dead.exists() and mine.exists() and other.exists() and live.exists()
    finally:
        sleeper.kill()
        sleeper.wait()


def test_a_write_leaves_no_temporary_and_the_lock_sweeps_on_entry(tmp_path):
    write_atomic(tmp_path / "a.csv", "x\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv"]
    dead = tmp_path / f".a.csv{TEMP_MARKER}{_dead_pid()}-zz{TEMP_SUFFIX}"
    dead.write_text("half")
    with results_lock(tmp_path):
        assert not dead.exists()
    assert (tmp_path / "a.csv").read_text() == "x\n" and os.getpid()


def test_a_folder_removed_during_the_sweep_is_skipped(tmp_path, monkeypatch):
    """`-o /tmp`: other programs remove their folders while the sweep walks. Staged here: the walk lists
    `gone`, which another process then removes before the walk reads it."""
    import shutil

    for name in ("gone", "kept"):
        (tmp_path / name).mkdir()
        (tmp_path / name / f".a.csv{TEMP_MARKER}{_dead_pid()}-r{TEMP_SUFFIX}").write_text("half")
    real_scandir = os.scandir

    def scandir(path="."):
        if isinstance(path, (str, os.PathLike)) and os.path.basename(os.fspath(path)) == "gone":
            monkeypatch.setattr(os, "scandir", real_scandir)   # rmtree lists folders too
            shutil.rmtree(path)
        return real_scandir(path)

    monkeypatch.setattr(os, "scandir", scandir)
    assert sweep_temporaries(tmp_path) == 1
    assert not (tmp_path / "gone").exists() and list((tmp_path / "kept").iterdir()) == []
