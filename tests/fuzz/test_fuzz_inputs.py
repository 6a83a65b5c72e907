"""Property-based fuzzing of every input a user hands us: cells, limit files, path CSVs.

Whatever the mutation, a command ends with exit code 0, 1 or 2, never a
traceback; exit 2 comes with exactly one line naming the problem; mutations
that are certainly invalid must give exit 2. The number of generated cases is
counted and checked (COBOTPLAN_FUZZ_EXAMPLES per target; CI's default gives
more than 1,000 in all).
"""
import copy
import math
import os

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from cobotplan.cli import app

pytestmark = pytest.mark.slow  # end-to-end runs: `pytest -m "not slow"` skips them

EXAMPLES = int(os.environ.get("COBOTPLAN_FUZZ_EXAMPLES", "400"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much,
                                       HealthCheck.function_scoped_fixture])
CASES = {"cell": 0, "limits": 0, "path": 0}

PAPER = yaml.safe_load(open("configs/paper_cell.yaml"))
MODEL_DICTS = ("limits", "robot", "bounds", "spline", "optimizer")  # dicts whose keys are fixed
BAD_VALUES = st.one_of(
    st.sampled_from([math.nan, math.inf, -math.inf, 1e300, -1e300, 0, -1, -0.5, 1e-300, None, True, "", "abc",
                     [], {}, [1, 2], {"x": 1}, "1e999", 2**70]),
    st.text(max_size=12), st.integers(), st.floats(allow_nan=True, allow_infinity=True))
GARBAGE = st.one_of(st.binary(max_size=200), st.just(b""), st.just(b"\x00\xff\xfe"), st.just(b"\n\n"),
                    st.just(b"\xef\xbb\xbf"), st.text(max_size=200).map(str.encode))


def _invoke(args):
    res = CliRunner().invoke(app, args)
    text = res.output + (res.stderr if res.stderr_bytes is not None else "")
    assert "Traceback" not in text, text
    assert res.exception is None or isinstance(res.exception, SystemExit), repr(res.exception)
    assert res.exit_code in (0, 1, 2), (res.exit_code, text)
    if res.exit_code == 2:
        lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
        assert len(lines) == 1 and lines[0].startswith("error: "), res.stderr
    return res


def _paths(node, prefix=()):
    """Every (path, container) location in a nested config."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield prefix + (k,)
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield prefix + (i,)
            yield from _paths(v, prefix + (i,))


ALL_PATHS = list(_paths(PAPER))


def _parent(cfg, path):
    node = cfg
    for p in path[:-1]:
        node = node[p]
    return node


@st.composite
def mutated_cells(draw):
    """(config, certainly_invalid)."""
    cfg = copy.deepcopy(PAPER)
    kind = draw(st.sampled_from(["value", "delete", "unknown", "inside", "unreachable", "duplicate",
                                 "same_point", "unknown_point", "garbage"]))
    if kind == "garbage":
        return draw(GARBAGE), True
    if kind == "value":
        path = draw(st.sampled_from(ALL_PATHS))
        _parent(cfg, path)[path[-1]] = draw(BAD_VALUES)
        return cfg, False
    if kind == "delete":
        path = draw(st.sampled_from([p for p in ALL_PATHS if not isinstance(p[-1], int)]))
        del _parent(cfg, path)[path[-1]]
        return cfg, path in (("name",), ("points",), ("sequences",))
    if kind == "unknown":
        target = draw(st.sampled_from(MODEL_DICTS + ("<root>",)))
        node = cfg if target == "<root>" else cfg.setdefault(target, {})
        node["not_a_key_" + draw(st.text("abcxyz", min_size=1, max_size=5))] = draw(BAD_VALUES)
        return cfg, True
    names = sorted(cfg["points"])
    name = draw(st.sampled_from(names))
    if kind == "inside":  # a point at an obstacle's or the robot's centre
        shape = draw(st.sampled_from(cfg["obstacles"] + [{"shape": "robot"}]))
        if shape["shape"] == "box":
            c = [(a + b) / 2 for a, b in zip(shape["min"], shape["max"])]
        elif shape["shape"] == "cylinder":
            c = list(shape["center"]) + [(shape["z_min"] + shape["z_max"]) / 2]
        elif shape["shape"] == "robot":
            c = list(cfg["robot"]["base"])
        else:
            c = list(shape["center"])
        used = {m[k] for s in cfg["sequences"] for m in s["moves"] for k in ("start", "end")}
        name = draw(st.sampled_from(sorted(used)))
        cfg["points"][name] = c
        return cfg, True
    if kind == "unreachable":
        used = {m[k] for s in cfg["sequences"] for m in s["moves"] for k in ("start", "end")}
        name = draw(st.sampled_from(sorted(used)))
        cfg["points"][name] = [draw(st.sampled_from([5.0, -7.0, 40.0])), 0.0, 0.5]
        return cfg, True
    seq = draw(st.sampled_from(cfg["sequences"]))
    move = draw(st.sampled_from(seq["moves"]))
    if kind == "duplicate":  # two moves with one name
        seq["moves"][0]["name"] = "dup"
        seq["moves"][-1]["name"] = "dup"
        return cfg, len(seq["moves"]) > 1
    if kind == "same_point":
        move["end"] = move["start"]
        return cfg, True
    move[draw(st.sampled_from(["start", "end"]))] = "no_such_point_" + draw(st.text("pqr", max_size=3))
    return cfg, True


def _write(path, data):
    if isinstance(data, bytes):
        path.write_bytes(data)
    else:
        path.write_text(yaml.safe_dump(data, allow_unicode=True))


@FUZZ
@given(case=mutated_cells())
def test_fuzzed_cells(case, tmp_path_factory):
    CASES["cell"] += 1
    cfg, invalid = case
    d = tmp_path_factory.mktemp("cell")
    _write(d / "cell.yaml", cfg)
    res = _invoke(["check", str(d / "cell.yaml")])
    if invalid:
        assert res.exit_code == 2
        # optimize refuses the same input before computing or writing anything
        res = _invoke(["optimize", str(d / "cell.yaml"), "-o", str(d / "out"), "--no-figures"])
        assert res.exit_code == 2 and not (d / "out").exists()


LIMITS = {"v_max": 0.1, "a_max": 0.1, "j_max": 0.15, "chord_error": 2.5e-6, "dt": 0.001}
PATH_CSV = "x,y,z\n0,0,0\n0.02,0.01,0\n0.04,0.03,0.01\n0.05,0.05,0.02\n"


@st.composite
def mutated_limits(draw):
    kind = draw(st.sampled_from(["value", "unknown", "garbage", "nonpositive"]))
    cfg = dict(LIMITS)
    if kind == "garbage":
        return draw(GARBAGE), True
    key = draw(st.sampled_from(sorted(LIMITS)))
    if kind == "value":
        cfg[key] = draw(BAD_VALUES)
        return cfg, False
    if kind == "nonpositive":
        cfg[key] = draw(st.sampled_from([0, -1, -1e-9, -1e300, math.nan, math.inf]))
        return cfg, True
    cfg["x_" + key] = 1.0
    return cfg, True


@FUZZ
@given(case=mutated_limits())
def test_fuzzed_limit_files(case, tmp_path_factory):
    CASES["limits"] += 1
    cfg, invalid = case
    d = tmp_path_factory.mktemp("limits")
    _write(d / "limits.yaml", cfg)
    (d / "path.csv").write_text(PATH_CSV)
    res = _invoke(["profile", str(d / "path.csv"), "--limits", str(d / "limits.yaml"), "-o", str(d / "out.csv")])
    if invalid:
        assert res.exit_code == 2 and not (d / "out.csv").exists()
    if res.exit_code == 0:
        assert (d / "out.csv").read_text().startswith("t,x,y,z,s,v,a,j\n")


NUMBERS = st.sampled_from(["nan", "inf", "-inf", "1e300", "-1e300", "abc", "", "0x10", "1e-300", "1,2"])


@st.composite
def mutated_paths(draw):
    kind = draw(st.sampled_from(["garbage", "number", "header", "duplicate_row", "truncate", "few_rows",
                                 "collinear", "bytes"]))
    lines = PATH_CSV.splitlines()
    if kind == "garbage":
        return draw(GARBAGE), False
    if kind == "number":
        r = draw(st.integers(1, len(lines) - 1))
        cells = lines[r].split(",")
        value = draw(NUMBERS)
        cells[draw(st.integers(0, 2))] = value
        lines[r] = ",".join(cells)
        return ("\n".join(lines) + "\n").encode(), value not in ("1e-300", "1,2")  # the rest: not finite metres
    if kind == "header":
        lines[0] = draw(st.sampled_from(["a,b,c", "x,y", "", "x;y;z", "X,Y,Q"]))
        return ("\n".join(lines) + "\n").encode(), True
    if kind == "duplicate_row":  # coincident consecutive control points
        r = draw(st.integers(1, len(lines) - 1))
        lines.insert(r, lines[r])
        return ("\n".join(lines) + "\n").encode(), True
    if kind == "truncate":
        text = PATH_CSV.encode()
        return text[: draw(st.integers(0, len(text)))], False
    if kind == "few_rows":  # header and 0..2 points: too few for a cubic, or (through) for any path
        n = draw(st.integers(0, 3))
        return ("\n".join(lines[:n]) + "\n").encode(), "few"
    if kind == "collinear":
        return b"x,y,z\n0,0,0\n0.01,0,0\n0.02,0,0\n0.03,0,0\n0.03,0,0\n", True
    raw = bytearray(PATH_CSV.encode())
    for _ in range(draw(st.integers(1, 5))):
        raw[draw(st.integers(0, len(raw) - 1))] = draw(st.integers(0, 255))
    return bytes(raw), False


@FUZZ
@given(case=mutated_paths(), through=st.booleans())
def test_fuzzed_path_csvs(case, through, tmp_path_factory):
    CASES["path"] += 1
    data, invalid = case
    if invalid == "few":
        invalid = not through or data.count(b"\n") < 3  # two waypoints still make a line
    d = tmp_path_factory.mktemp("path")
    (d / "path.csv").write_bytes(data)
    res = _invoke(["profile", str(d / "path.csv"), "-o", str(d / "out.csv")] + (["--through"] if through else []))
    if invalid:
        assert res.exit_code == 2
    if res.exit_code == 2:
        assert not (d / "out.csv").exists()
    else:
        assert res.exit_code == 0  # a path that was accepted is profiled and verified


def test_fuzz_case_count():
    """Runs after the three fuzz tests (file order): the suite really generated its cases."""
    if not all(CASES.values()):
        pytest.skip("run with the fuzz tests above")
    assert sum(CASES.values()) >= min(1000, 3 * EXAMPLES), CASES
