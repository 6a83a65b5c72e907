"""The search's rate with a mesh: the paper cell's A2-3 with its fixture drawn as a 12,288-triangle mesh (the
box's faces subdivided: the same solid, so the same optimum), beside the same move with the primitive box; and
what a mesh read costs.
    .venv/bin/python benchmarks/mesh_rate.py [iterations]
"""
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from cobotplan.model.cell import load_cell
from cobotplan.planning.problem import MoveProblem

MOVE, FIXTURE = "A2-3", "fixture_A2-3"


def _rates(evaluation_rates, cell, iterations: int, repeats: int) -> list[float]:
    move = next(m for m in cell.moves if m.name == MOVE)
    return evaluation_rates(MoveProblem(move, 8, 4, cell.bounds, 50), iterations, repeats)


def meshed_paper_cell(folder: Path):
    """configs/paper_cell.yaml with FIXTURE as a mesh of its box, subdivided five times."""
    import trimesh

    data = yaml.safe_load(open("configs/paper_cell.yaml"))
    k = next(i for i, o in enumerate(data["obstacles"]) if o["name"] == FIXTURE)
    box = data["obstacles"][k]
    lo, hi = np.array(box["min"]), np.array(box["max"])
    tri = trimesh.creation.box(hi - lo, transform=trimesh.transformations.translation_matrix((lo + hi) / 2))
    for _ in range(5):
        tri = tri.subdivide()
    tri.export(folder / "fixture.stl")
    data["obstacles"][k] = {"name": FIXTURE, "shape": "mesh", "file": "fixture.stl", "margin": box["margin"]}
    (folder / "cell.yaml").write_text(yaml.safe_dump(data))
    return load_cell(folder / "cell.yaml")


def read_costs(cell) -> tuple[float, float]:
    """ns per read: the grid's lower bound alone, and the refined read near the surface (the exact BVH)."""
    from cobotplan.geometry import _sdf

    move = next(m for m in cell.moves if m.name == MOVE)
    keep = move.keepouts
    k = next(i for i, s in enumerate(keep.shapes) if s.name == FIXTURE)
    shape = keep.shapes[k]
    lo, hi = shape.solid.mesh.bounds
    pts = np.random.default_rng(0).uniform(lo - 0.05, hi + 0.05, (20000, 3))
    near = pts[np.abs(shape.signed_distance(pts)) < 0.04][:2000]
    grid_row = np.array(shape.solid.row(offset=int(keep.params[k, 0])))
    out = []
    for row, points in ((grid_row, pts), (keep.params[k], near)):
        args = (keep.kinds[k:k + 1], np.ascontiguousarray(row[None, :]), keep.grid)
        _sdf.min_distances(points[:10], *args)
        walls = []
        for _ in range(5):
            t = time.perf_counter()
            _sdf.min_distances(points, *args)
            walls.append((time.perf_counter() - t) / len(points))
        out.append(statistics.median(walls) * 1e9)
    return out[0], out[1]


def report(evaluation_rates, iterations: int = 2000, repeats: int = 3) -> None:
    """evaluation_rates: benchmarks/run.py's (whole ABC searches, evaluations per second)."""
    with tempfile.TemporaryDirectory() as folder:
        meshed = meshed_paper_cell(Path(folder))
        solid = next(s for s in meshed.obstacles if s.name == FIXTURE).solid
        rates = _rates(evaluation_rates, meshed, iterations, repeats)
        boxed = _rates(evaluation_rates, load_cell("configs/paper_cell.yaml"), iterations, repeats)
        grid_ns, exact_ns = read_costs(meshed)
    print(f"  with a {solid.mesh.triangles:,}-triangle mesh (paper {MOVE}'s fixture, grid "
          f"{' x '.join(map(str, solid.grid.dims))}, bound {solid.grid.bound_m * 1e3:.1f} mm): "
          f"{statistics.median(rates):10,.0f} evaluations/s (one core, ABC over {iterations} cycles; target >= 50,000)"
          f" | the same fixture as a primitive box: {statistics.median(boxed):10,.0f}")
    print(f"    a mesh read: the grid's bound {grid_ns:.0f} ns; refined to the exact distance near the surface "
          f"{exact_ns:.0f} ns")


if __name__ == "__main__":
    from run import evaluation_rates

    report(evaluation_rates, int(sys.argv[1]) if len(sys.argv) > 1 else 2000)
