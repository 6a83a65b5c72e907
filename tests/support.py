"""Helpers shared by the test packages (tests/ is on pytest's pythonpath) and the benchmarks."""
from dataclasses import dataclass

import numpy as np
import pytest


# One small batch shared by the determinism and kill-and-resume tests: straight and blocked moves.
BATCH_MOVES = "A1-2,A2-3,A6-7,B4-5,B6-7"
BATCH_SETTINGS = ["--iterations", "1500", "--seed", "11", "--no-timing", "--no-figures", "--json"]
BATCH_ARGS = ["configs/paper_cell.yaml", "--moves", BATCH_MOVES, *BATCH_SETTINGS]
# Where a test only needs a run to interrupt, or another backend's run to compare: two of the batch's moves,
# a straight one (done at once) and a blocked one (seconds). Each move's seed is its index among the cell's
# moves and neither chains to the other, so their files are the batch's own: batch_runs is their reference.
SHORT_MOVES = "A1-2,A6-7"
SHORT_ARGS = ["configs/paper_cell.yaml", "--moves", SHORT_MOVES, *BATCH_SETTINGS]


def move_files(root, moves: str = SHORT_MOVES) -> dict:
    """The files of these moves under root (trajectory, joints, control points), as bytes, by relative path,
    and their summary.json entries: what a run of them must reproduce."""
    import json
    from pathlib import Path

    root = Path(root)
    names = moves.split(",")
    files = {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*.csv"))
             if p.parent.name in ("trajectories", "joints", "control_points") and p.name.split(".")[0] in names}
    summary = json.loads((root / "summary.json").read_text())["moves"]
    return {**files, "summary": {m: summary[m] for m in names}}


def result_files(root) -> dict:
    """Every result file under root (not the cache), as bytes, by relative path."""
    from pathlib import Path

    root = Path(root)
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*"))
            if p.is_file() and ".cache" not in p.parts}


@pytest.fixture(scope="session")
def batch_runs(tmp_path_factory):
    """The batch run uninterrupted with --jobs 1 and --jobs 2."""
    from typer.testing import CliRunner

    from cobotplan.cli import app

    out = {}
    for jobs in ("1", "2"):
        d = tmp_path_factory.mktemp(f"batch-jobs{jobs}")
        res = CliRunner().invoke(app, ["optimize", *BATCH_ARGS, "-o", str(d), "--jobs", jobs])
        assert res.exit_code == 0, res.output
        out[jobs] = d
    return out


def topp_time(path, limits, n=40000):
    """Exact acceleration-limited time-optimal parameterization (v^2 passes over arc length)."""
    s = np.linspace(0, path.length, n)
    kappa = path.curvature(path.parameter_at(s))
    cap2 = np.minimum(limits.v_max**2, limits.a_max / np.maximum(kappa, 1e-300))
    v2 = cap2.copy()
    v2[0] = v2[-1] = 0.0
    ds = np.diff(s)
    for k in range(n - 1):
        v2[k + 1] = min(v2[k + 1], v2[k] + 2 * limits.a_max * ds[k])
    for k in range(n - 2, -1, -1):
        v2[k] = min(v2[k], v2[k + 1] + 2 * limits.a_max * ds[k])
    v = np.sqrt(v2)
    return float(np.sum(2 * ds / (v[1:] + v[:-1])))


def topp_paths(rng):
    """The paths the profile is compared with TOPP on (a fixed one, a random one)."""
    from cobotplan.path.bspline import BSpline

    return [BSpline(np.array([[0, 0, 0], [0.2, 0.0, 0], [0.3, 0.25, 0], [0.1, 0.35, 0.05],
                               [0.25, 0.55, 0.1], [0.5, 0.5, 0.1], [0.6, 0.3, 0.1], [0.8, 0.3, 0.1]])),
             BSpline(rng.uniform(-0.4, 0.4, size=(8, 3)))]


# a toy constrained problem with a known optimum, for the optimisers
@dataclass
class Ev:
    times: np.ndarray
    violations: np.ndarray


class Toy:
    """min sum (x - 0.3)^2  s.t.  x0 + x1 >= 1,  x in [0, 1]^4.  Optimum x0 = x1 = 0.5: f = 0.08."""

    dim = 4
    lower = np.zeros(4)
    upper = np.ones(4)

    def __init__(self):
        self.nfev = 0

    def evaluate(self, X):
        X = np.atleast_2d(X)
        self.nfev += X.shape[0]
        v = np.maximum(0.0, 1.0 - X[:, 0] - X[:, 1])
        f = np.where(v == 0, ((X - 0.3) ** 2).sum(axis=1), np.inf)
        return Ev(f, v)


def mesh_shape(folder, tri, name: str = "part", role=None, margin: float = 0.0, **cfg):
    """A mesh Shape from a trimesh object written to folder (an STL), loaded as `shape: mesh` loads it."""
    from cobotplan.config.cell_schema import MeshConfig
    from cobotplan.geometry.kinds import Role
    from cobotplan.model.cell import _bare_shape

    tri.export(folder / f"{name}.stl")
    config = MeshConfig(name=name, shape="mesh", file=f"{name}.stl", margin=margin, **cfg)
    return _bare_shape(config, role or Role.OBSTACLE, "obstacles.0", folder)
