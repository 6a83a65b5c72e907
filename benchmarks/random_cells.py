"""Cells nobody designed: seeded random clutter between random points, `compare --rrt` on each, and
per cell the optimum beside RRT* + shortcut, the route estimate and the gap, with what went wrong.

    python benchmarks/random_cells.py [CELLS] [SEED]     (make random-cells; default 8 cells, seed 1)

Half the cells get the paper's slow, jerk-bound limits, half fast ones (1 m/s, 2 m/s^2, 10 m/s^3).
Each move's line gets a blocker at a random point along it with probability BLOCKED, so most moves
must bend; the points keep their margins clear. The cells are written to results/random/<cell>.yaml
beside their results, so any one can be rerun with `cobotplan compare`.
"""
import sys
from pathlib import Path

import numpy as np
import yaml

from zoo import compare_cell, report_rows

OUT = Path("results/random")
BLOCKED = 0.7          # probability that a move's line gets a blocker
EXTRA_OBSTACLES = (1, 5)
SLOW = {"v_max": 0.2, "a_max": 0.2, "j_max": 0.5}
FAST = {"v_max": 1.0, "a_max": 2.0, "j_max": 10.0}
BOUNDS = {"x": [-0.2, 0.95], "y": [-0.75, 0.75], "z": [0.05, 0.75]}
MARGIN = 0.02


def _distance(p: np.ndarray, o: dict) -> float:
    """How far p is from the shape's surface (negative inside)."""
    if o["shape"] == "sphere":
        return float(np.linalg.norm(p - o["center"]) - o["radius"])
    if o["shape"] == "box":
        lo, hi = np.asarray(o["min"]), np.asarray(o["max"])
        out = np.maximum(np.maximum(lo - p, p - hi), 0.0)
        return float(np.linalg.norm(out)) if out.any() else float(-np.min(np.minimum(p - lo, hi - p)))
    radial = np.hypot(p[0] - o["center"][0], p[1] - o["center"][1]) - o["radius"]
    axial = max(o["z_min"] - p[2], p[2] - o["z_max"])
    return float(np.hypot(max(radial, 0.0), max(axial, 0.0))) if max(radial, axial) > 0 else max(radial, axial)


def _shape(rng: np.random.Generator, at: np.ndarray, name: str) -> dict:
    kind = rng.choice(["box", "cylinder", "sphere"])
    r = lambda v: [round(float(x), 3) for x in v]  # noqa: E731 - short rounding for a readable YAML
    if kind == "box":
        half = rng.uniform([0.02, 0.02, 0.05], [0.2, 0.2, 0.3])
        return {"shape": "box", "name": name, "min": r(at - half), "max": r(at + half), "margin": MARGIN}
    if kind == "cylinder":
        return {"shape": "cylinder", "name": name, "center": r(at[:2]), "radius": round(float(rng.uniform(0.02, 0.1)), 3),
                "z_min": 0.0, "z_max": round(float(at[2] + rng.uniform(0.05, 0.3)), 3), "margin": MARGIN}
    return {"shape": "sphere", "name": name, "center": r(at), "radius": round(float(rng.uniform(0.04, 0.15)), 3),
            "margin": MARGIN}


def random_cell(rng: np.random.Generator, name: str, limits: dict) -> dict:
    """Four points in the arm's reach, three moves between them, blockers on most lines, extra clutter."""
    points: list[np.ndarray] = []
    while len(points) < 4:
        p = rng.uniform([0.15, -0.6, 0.1], [0.85, 0.6, 0.6])
        if 0.3 < np.linalg.norm(p) < 1.0 and all(np.linalg.norm(p - q) > 0.3 for q in points):
            points.append(p)
    centres = [points[k] + rng.uniform(0.3, 0.7) * (points[k + 1] - points[k])
               for k in range(3) if rng.random() < BLOCKED]
    centres += [rng.uniform([0.25, -0.5, 0.1], [0.8, 0.5, 0.5]) for _ in range(int(rng.integers(*EXTRA_OBSTACLES)))]
    obstacles = []
    for k, c in enumerate(centres):
        for _ in range(20):  # shrink-free retries: a shape that swallows a point is drawn again
            o = _shape(rng, c, f"o{k}")
            if all(_distance(p, o) > MARGIN + 0.03 for p in points):
                obstacles.append(o)
                break
    return {"name": name, "limits": limits, "robot": {"base": [0.0, 0.0, 0.0], "min_distance": 0.2, "max_reach": 1.1},
            "bounds": BOUNDS, "obstacles": obstacles,
            "points": {f"p{k}": [round(float(x), 3) for x in p] for k, p in enumerate(points)},
            "sequences": [{"name": "R", "moves": [{"start": f"p{k}", "end": f"p{k + 1}"} for k in range(3)]}]}


def main(cells: int, seed: int) -> None:
    from cobotplan.output.files import write_atomic

    rngs = [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(cells)]
    print(f"{cells} random cells (seed {seed}), `compare --rrt` each (2-core machine; wall = the whole command)")
    print(f"  {'cell':9} {'limits':6} {'obst.':>5} {'optimal':>8} {'rrt*+sc':>8} {'estimate':>9} {'gap est.':>9} "
          f"{'worst move':>17} {'its bends':>10} {'slower than rrt*+sc':>20} {'verified':>9} {'wall':>7}")
    gaps, losses = [], 0
    for k, rng in enumerate(rngs):
        fast = k % 2 == 1
        cell = random_cell(rng, f"random{k}", FAST if fast else SLOW)
        cell_file = OUT / f"{cell['name']}.yaml"
        write_atomic(cell_file, yaml.safe_dump(cell, sort_keys=False))
        out = OUT / cell["name"]
        summary, wall = compare_cell(cell_file, out)
        rows = report_rows(out)
        optimal = {r["move"]: r for r in rows if r["method"] == "optimal"}
        shortcut = {r["move"]: float(r["time_s"]) for r in rows if r["method"] == "rrtstar+shortcut"}
        lost = [m for m, r in optimal.items() if float(r["time_s"]) > shortcut.get(m, np.inf) + 1e-9]
        losses += len(lost)
        estimate = sum(float(r["route_estimate_s"]) for r in optimal.values())
        worst = max(optimal.values(), key=lambda r: float(r["gap_to_estimate_pct"]))
        gaps += [float(r["gap_to_estimate_pct"]) for r in optimal.values()]
        cycle = summary["cycle_time_s"]
        print(f"  {cell['name']:9} {'fast' if fast else 'slow':6} {len(cell['obstacles']):5d} {cycle['optimal']:8.3f} "
              f"{cycle.get('rrtstar+shortcut', float('nan')):8.3f} {estimate:9.3f} "
              f"{100 * (cycle['optimal'] / estimate - 1):8.2f}% "
              f"{worst['move'] + ' ' + format(float(worst['gap_to_estimate_pct']), '.2f') + '%':>17} "
              f"{float(worst['bend_cost_pct']):9.2f}% "
              f"{', '.join(lost) or 'none':>20} {str(summary['verification']['passed']):>9} {wall:6.1f}s")
    print(f"  moves: {len(gaps)}, median gap to estimate {np.median(gaps):.2f} %, worst {max(gaps):.2f} %, "
          f"slower than RRT* + shortcut: {losses}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 8, int(sys.argv[2]) if len(sys.argv) > 2 else 1)
