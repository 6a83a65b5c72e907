"""Helpers of the hardening suite: a small cell, a CLI call that never hides a traceback, tree listings."""
import copy
from pathlib import Path

import yaml
from typer.testing import CliRunner

from cobotplan.cli import app

# Two free straight moves: an optimisation of it takes about a second.
MINI = {
    "name": "mini",
    "points": {"P": [0.5, 0.0, 0.3], "Q": [0.0, 0.5, 0.3], "R": [0.5, 0.3, 0.3]},
    "sequences": [{"name": "S", "moves": [{"start": "P", "end": "Q"}, {"start": "Q", "end": "R"}]}],
    "optimizer": {"iterations": 20, "colony_size": 8, "nelder_mead_evaluations": 50},
}


def mini_cell(directory: Path, filename: str = "cell.yaml", **changes) -> Path:
    cell = copy.deepcopy(MINI)
    cell.update(changes)
    path = Path(directory) / filename
    path.write_text(yaml.safe_dump(cell))
    return path


def optimised_mini(root: Path, *flags: str) -> Path:
    """The mini cell optimised into root/out (the fixtures that share one results directory)."""
    out = Path(root) / "out"
    assert invoke("optimize", mini_cell(root), "-o", out, *flags).exit_code == 0
    return out


def invoke(*args: str):
    """Run the CLI in-process; whatever happens, no traceback and a documented exit code."""
    res = CliRunner().invoke(app, [str(a) for a in args])
    text = res.output + (res.stderr or "")
    assert "Traceback" not in text, text
    assert res.exception is None or isinstance(res.exception, SystemExit), repr(res.exception)
    assert res.exit_code in (0, 1, 2), (res.exit_code, text)
    return res


def refused(res, *needles: str) -> str:
    """Exit 2 with exactly one line on stderr, naming what it should."""
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), res.stderr
    for needle in needles:
        assert needle in lines[0], lines[0]
    return lines[0]


def tree(root: Path) -> dict[str, tuple]:
    """Every path under root with its kind, size and modification time."""
    root = Path(root)
    return {str(p.relative_to(root)): (p.is_dir(), p.stat().st_size if p.is_file() else 0, p.stat().st_mtime_ns)
            for p in sorted(root.rglob("*"))}
