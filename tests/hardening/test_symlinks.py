"""The lock is never written through a symlink, and a rerun deletes only files this tool wrote, by content
hash, inside the results directory through no symlink (issue 40, class 6)."""
import hashlib
import json

from hardening.common import invoke, mini_cell, refused


def test_a_planted_lock_symlink_is_refused_and_its_target_untouched(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    victim = tmp_path / "precious.txt"
    victim.write_text("keep me")
    (out / ".cobotplan.lock").symlink_to(victim)
    refused(invoke("optimize", mini_cell(tmp_path), "-o", out, "--no-figures"), ".cobotplan.lock", "symbolic link")
    assert victim.read_text() == "keep me"


def test_a_rerun_deletes_only_what_it_wrote(tmp_path):
    out = tmp_path / "out"
    cell = mini_cell(tmp_path)
    assert invoke("optimize", cell, "-o", out, "--no-figures").exit_code == 0
    manifest = out / ".cobotplan-files.json"
    listed = json.loads(manifest.read_text())
    assert listed["summary.json"] == hashlib.sha256((out / "summary.json").read_bytes()).hexdigest()
    # a folder of the user's behind a symlink, and a file of the user's in the results folder, both listed
    # in an edited manifest with their true hashes: neither is this tool's to delete
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "victim.txt").write_text("theirs")
    (out / "link").symlink_to(elsewhere, target_is_directory=True)
    (out / "notes.txt").write_text("mine")
    sha = {name: hashlib.sha256(text.encode()).hexdigest() for name, text in (("theirs", "theirs"), ("mine", "mine"))}
    listed.update({"link/victim.txt": sha["theirs"], "trajectories/S2-3.csv": "0" * 64})
    manifest.write_text(json.dumps(listed))
    res = invoke("optimize", cell, "-o", out, "--no-figures", "--moves", "S1-2")
    assert res.exit_code == 0
    assert (elsewhere / "victim.txt").read_text() == "theirs"      # behind a symlink: never
    assert (out / "trajectories" / "S2-3.csv").exists()             # changed since it was written: kept
    assert (out / "notes.txt").read_text() == "mine"                # never listed: never
    # an unedited manifest still removes what the run no longer writes
    assert invoke("optimize", cell, "-o", out, "--no-figures").exit_code == 0
    assert invoke("optimize", cell, "-o", out, "--no-figures", "--moves", "S1-2").exit_code == 0
    assert not (out / "trajectories" / "S2-3.csv").exists()
