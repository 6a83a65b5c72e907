"""Property: no name, output path or CSV that hypothesis generates makes a write outside the -o directory.

Each case runs in a fresh directory three levels below the test's root; the whole root is listed
before and after, except the resolved -o directory itself.
"""
import os
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hardening.common import MINI, invoke, mini_cell, tree

pytestmark = pytest.mark.slow

EXAMPLES = max(int(os.environ.get("COBOTPLAN_FUZZ_EXAMPLES", "400")) // 16, 5)
CASES = settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
                 suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
SEGMENTS = st.one_of(st.sampled_from(["..", ".", "", "/", "a/b", "../..", "x" * 70, "\x00", " ", "-", ".tmp",
                                      ".cobotplan-part-1-x.tmp", "trajectories", "summary.json"]),
                     st.text(min_size=1, max_size=12))


def _outside(root: Path, out: Path) -> dict:
    if "\x00" in str(out):  # refused as a path: nothing may be written anywhere
        out = root / "\x01none"
    out = Path(os.path.realpath(out))  # ".." taken lexically where a folder is still missing, as the OS will
    # a folder's mtime changes when -o is created in it: folders count by their existence only, and
    # the folders leading to -o are -o's own (mkdir -p)
    return {k: (v if not v[0] else True) for k, v in tree(root).items()
            if not (root / k).resolve().is_relative_to(out) and not (v[0] and out.is_relative_to((root / k).resolve()))}


def _case(prepare) -> None:
    """prepare(work) writes the inputs and returns (the -o directory, the commands to run)."""
    with tempfile.TemporaryDirectory() as top:
        root = Path(top)
        work = root / "a" / "b" / "c"
        work.mkdir(parents=True)
        out, commands = prepare(work)
        before = _outside(root, out)
        for args in commands:
            invoke(*args)
        assert _outside(root, out) == before


@CASES
@given(name=SEGMENTS, where=st.sampled_from(["cell", "sequence", "move", "point"]))
def test_names(name, where):
    def prepare(work):
        changes = {"cell": {"name": name},
                   "sequence": {"sequences": [dict(MINI["sequences"][0], name=name)]},
                   "move": {"sequences": [dict(MINI["sequences"][0],
                                               moves=[dict(MINI["sequences"][0]["moves"][0], name=name)])]},
                   "point": {"points": dict(MINI["points"], **{name: [0.4, 0.4, 0.3]})}}[where]
        cell, out = mini_cell(work, **changes), work / "out"
        return out, [("optimize", cell, "-o", out, "--no-figures", "--moves", "S1-2"),
                     ("compare", cell, "--results", out, "--no-figures")]
    _case(prepare)


@CASES
@given(parts=st.lists(SEGMENTS, min_size=1, max_size=3))
def test_output_paths(parts):
    def prepare(work):
        out = Path(str(work / "out") + "/" + "/".join(parts))
        (work / "p.csv").write_text("x,y,z\n0,0,0.2\n0.1,0,0.2\n0.2,0.1,0.2\n0.3,0.1,0.2\n")
        cell = mini_cell(work)
        return out, [("profile", work / "p.csv", "-o", out),
                     ("optimize", cell, "-o", out, "--no-figures", "--moves", "S1-2")]
    _case(prepare)


@CASES
@given(text=st.text(max_size=300), header=st.sampled_from(["x,y,z\n", "", "t,x,y,z,s,v,a,j\n"]))
def test_csv_inputs(text, header):
    def prepare(work):
        out = work / "out"
        out.mkdir()
        (work / "p.csv").write_text(header + text)
        return out, [("profile", work / "p.csv", "-o", out / "o.csv", "--through"), ("verify", work / "p.csv")]
    _case(prepare)
