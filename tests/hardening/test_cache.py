"""The move cache trusts none of its entries (issue 40, class 4): a swapped entry, a crafted pickle and
random bytes are misses, recomputed; every input file of the arm is in the key."""
import json
import pickle
import re
import shutil
import struct
import subprocess
import sys

import pytest
import yaml

from hardening.common import invoke, mini_cell
from support import result_files
from tests.arm.common import ARM_MINI


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    root = tmp_path_factory.mktemp("cache")
    cell = mini_cell(root)
    out = root / "out"
    assert invoke("optimize", cell, "-o", out, "--no-figures", "--no-timing").exit_code == 0
    return cell, out


def _entries(out):
    found = sorted((out / ".cache").glob("*.npz"))
    assert found, "no cache entry in the data-only format"
    return found


def _rerun(cell, out, tmp_path, damage):
    again = tmp_path / "again"
    shutil.copytree(out, again)
    damage(_entries(again))
    res = invoke("optimize", cell, "-o", again, "--no-figures", "--no-timing")
    assert res.exit_code == 0, res.output
    assert invoke("verify", again).exit_code == 0
    return again


def test_an_entry_under_another_move_s_key_is_not_served(run, tmp_path):
    cell, out = run
    first, second = _entries(out)[:2]

    def swap(entries):
        shutil.copyfile(entries[0], entries[1])

    again = _rerun(cell, out, tmp_path, swap)
    assert result_files(again) == result_files(out)   # each move its own plan, both in the cycle
    assert len(json.loads((again / "summary.json").read_text())["moves"]) == 2


class _Payload:
    def __init__(self, marker):
        self.marker = marker

    def __reduce__(self):
        import os

        return os.system, (f"touch {self.marker}",)


def test_a_crafted_pickle_runs_no_code(run, tmp_path):
    cell, out = run
    marker = tmp_path / "pwned"

    def plant(entries):
        for e in entries:
            e.write_bytes(pickle.dumps(_Payload(marker)))

    again = _rerun(cell, out, tmp_path, plant)
    assert not marker.exists()
    assert result_files(again) == result_files(out)


def test_random_bytes_are_a_miss(run, tmp_path, rng):
    cell, out = run

    def scramble(entries):
        for e in entries:
            e.write_bytes(rng.bytes(3000))

    assert result_files(_rerun(cell, out, tmp_path, scramble)) == result_files(out)


def test_an_edited_collision_mesh_changes_the_cell_s_key(tmp_path):
    """Every collision mesh's bytes are in the arm's hash, and so in every cache key (an edited mesh served
    stale plans)."""
    from cobotplan.arm.model import SHIPPED, models_dir

    def tetra(scale: float) -> bytes:
        v = [(0, 0, 0), (0.05 * scale, 0, 0), (0, 0.05, 0), (0, 0, 0.05)]
        faces = [(0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)]
        body = b"".join(struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *v[i]) for i in f) + b"\0\0"
                        for f in faces)
        return b"\0" * 80 + struct.pack("<I", len(faces)) + body

    text = (models_dir() / SHIPPED["kinova_gen3"].relative_path).read_text()
    text = re.sub(r"(<collision>.*?<geometry>).*?(</geometry>)", lambda m: m[1] + '<mesh filename="tetra.stl"/>' + m[2],
                  text, flags=re.S)
    (tmp_path / "gen3.urdf").write_text(text)
    arm = {"urdf": "gen3.urdf", "tool_frame": "end_effector_link", "tool_offset_m": [0, 0, 0.13],
           "home": [0, 0.35, 3.1416, -2.0, 0, -0.8, 1.5708], "joint_acceleration_limit": 5.0}
    (tmp_path / "cell.yaml").write_text(yaml.safe_dump({**ARM_MINI, "robot": {**ARM_MINI["robot"], "arm": arm}}))

    def cell_hash(scale):
        (tmp_path / "tetra.stl").write_bytes(tetra(scale))
        res = subprocess.run([sys.executable, "-m", "cobotplan", "check", str(tmp_path / "cell.yaml"), "--json"],
                             capture_output=True, text=True)
        assert res.returncode == 0, res.stderr
        return json.loads(res.stdout)["cell_hash"]

    assert cell_hash(1.0) == cell_hash(1.0)
    assert cell_hash(1.0) != cell_hash(1.5)


def _rewrite(entries, change):
    """Each entry read as the cache reads it, changed, and written back as a well-formed entry."""
    from cobotplan.batch.codec import dumps, loads

    for e in entries:
        header, plan = loads(e.read_bytes())
        e.write_bytes(dumps(change(plan), header))


def test_an_entry_whose_setpoints_were_edited_is_not_served(run, tmp_path):
    """A well-formed entry of the right move and seed whose trajectory no longer passes the move's checks
    (one setpoint moved 1 cm) is recomputed: an entry's claims are checked against its setpoints."""
    import dataclasses

    cell, out = run

    def nudge(plan):
        traj = plan.best.trajectory
        xyz = traj.xyz.copy()
        xyz[xyz.shape[0] // 2] += 0.01
        best = dataclasses.replace(plan.best, trajectory=dataclasses.replace(traj, xyz=xyz))
        return dataclasses.replace(plan, best=best)

    again = _rerun(cell, out, tmp_path, lambda entries: _rewrite(entries, nudge))
    assert result_files(again) == result_files(out)


def test_an_npz_that_pickles_or_names_other_types_runs_no_code(run, tmp_path):
    """The format's own ways in: an object array (numpy would unpickle it), a type the plan's fields never
    reach, and an array header that declares terabytes. Each is a miss; nothing runs, nothing allocates."""
    import io

    import numpy as np

    from cobotplan.batch.codec import loads

    cell, out = run
    marker = tmp_path / "pwned"
    header, _ = loads(_entries(out)[0].read_bytes())

    def crafted(tree: dict, **arrays) -> bytes:
        doc = {"format": "cobotplan-move-plan", "version": 1, "header": header, "plan": tree}
        buf = io.BytesIO()
        np.savez(buf, plan=np.frombuffer(json.dumps(doc).encode(), dtype=np.uint8), **arrays)
        return buf.getvalue()

    payload = np.empty(1, dtype=object)
    payload[0] = _Payload(marker)
    def declaring_terabytes() -> bytes:
        import zipfile

        npy = io.BytesIO()
        np.lib.format.write_array_header_1_0(npy, {"descr": "<f8", "fortran_order": False, "shape": (10**13,)})
        plan = io.BytesIO()
        np.save(plan, np.frombuffer(json.dumps({"format": "cobotplan-move-plan", "version": 1, "header": header,
                                                "plan": {"$array": "a0"}}).encode(), dtype=np.uint8))
        buf = io.BytesIO()
        with zipfile.ZipFile(buf, "w") as zf:
            zf.writestr("plan.npy", plan.getvalue())
            zf.writestr("a0.npy", npy.getvalue())
        return buf.getvalue()

    kinds = {
        "object array": crafted({"$array": "a0"}, a0=payload),
        "outside type": crafted({"$type": "cobotplan.output.files.ResultsSession", "f": {}}),
        "terabytes": declaring_terabytes(),
        "wrong field": crafted({"$type": "cobotplan.planning.results.MovePlan", "f": {"move": {"$array": "a0"}}},
                               a0=np.zeros(3)),
    }
    from cobotplan.batch.cache import MoveCache
    from cobotplan.model.cell import load_cell

    entry = _entries(out)[0]
    move = {m.name: m for m in load_cell(cell).moves}[header["move"]]
    for name, data in kinds.items():   # each read as a run reads it: a miss
        planted = tmp_path / name.replace(" ", "_")
        planted.mkdir()
        (planted / entry.name).write_bytes(data)
        assert MoveCache(planted).get(header["key"], move, header["seed"]) is None, name
        assert not marker.exists(), name
    assert MoveCache(out / ".cache").get(header["key"], move, header["seed"]) is not None   # the real one is served

    def plant(entries):   # and one run through the CLI, over every entry
        for e in entries:
            e.write_bytes(kinds["object array"])

    assert result_files(_rerun(cell, out, tmp_path, plant)) == result_files(out)
    assert not marker.exists()
