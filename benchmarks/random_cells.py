"""Cells nobody designed: seeded random clutter between random points, `compare --rrt` on each, and
per cell the optimum beside RRT* + shortcut, the route estimate and the gap, with what went wrong.

    python benchmarks/random_cells.py [CELLS] [SEED] [--arm]    (make random-cells; default 8 cells, seed 1)

Half the cells get the paper's slow, jerk-bound limits, half fast ones (1 m/s, 2 m/s^2, 10 m/s^3).
Each move's line gets a blocker at a random point along it with probability BLOCKED, so most moves
must bend; the points keep their margins clear. The cells are written to results/random/<cell>.yaml
beside their results, so any one can be rerun with `cobotplan compare`.

With --arm, every cell has the Gen3 (tool down) and a coworker's area, its points lie where the arm
reaches them (ARM_RING) and its shapes keep the tool's envelope off them; a cell the config refuses
(a point out of reach) is drawn again. They go to results/random_arm/, and the table adds how many
optima were slowed so that the arm can follow them, and how many moves the arm can follow on no route.
"""
import sys
from pathlib import Path

import numpy as np
import yaml

from zoo import compare_cell, report_rows

OUT = Path("results/random")
ARM_OUT = Path("results/random_arm")
ARM_RING = {"radius": (0.35, 0.6), "angle": (-1.4, 1.4), "z": (0.15, 0.45)}  # [m], [rad], [m] round the base
ARM_POINT_CLEARANCE = 0.12  # [m] a shape keeps this off every point: room for the tool's envelope
COWORKER = {"shape": "box", "name": "coworker", "min": [-0.2, 0.7, 0.0], "max": [1.0, 0.9, 1.0], "margin": 0.05}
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


def _point(rng: np.random.Generator, arm: bool) -> np.ndarray:
    if arm:
        r, angle, z = (rng.uniform(*ARM_RING[k]) for k in ("radius", "angle", "z"))
        return np.array([r * np.cos(angle), r * np.sin(angle), z])
    while True:
        p = rng.uniform([0.15, -0.6, 0.1], [0.85, 0.6, 0.6])
        if 0.3 < np.linalg.norm(p) < 1.0:
            return p


def random_cell(rng: np.random.Generator, name: str, limits: dict, arm: bool = False) -> dict:
    """Four points in the arm's reach, three moves between them, blockers on most lines, extra clutter."""
    points: list[np.ndarray] = []
    while len(points) < 4:
        p = _point(rng, arm)
        if all(np.linalg.norm(p - q) > 0.3 for q in points):
            points.append(p)
    centres = [points[k] + rng.uniform(0.3, 0.7) * (points[k + 1] - points[k])
               for k in range(3) if rng.random() < BLOCKED]
    centres += [rng.uniform([0.25, -0.5, 0.1], [0.8, 0.5, 0.5]) for _ in range(int(rng.integers(*EXTRA_OBSTACLES)))]
    obstacles = []
    for k, c in enumerate(centres):
        for _ in range(20):  # shrink-free retries: a shape that swallows a point is drawn again
            o = _shape(rng, c, f"o{k}")
            if all(_distance(p, o) > MARGIN + (ARM_POINT_CLEARANCE if arm else 0.03) for p in points):
                obstacles.append(o)
                break
    robot = {"base": [0.0, 0.0, 0.0], "min_distance": 0.2, "max_reach": 1.1}
    sequence = {"name": "R", "moves": [{"start": f"p{k}", "end": f"p{k + 1}"} for k in range(3)]}
    cell = {"name": name, "limits": limits, "robot": robot, "bounds": BOUNDS, "obstacles": obstacles,
            "points": {f"p{k}": [round(float(x), 3) for x in p] for k, p in enumerate(points)},
            "sequences": [sequence]}
    if arm:
        robot["arm"] = {"urdf": "kinova_gen3"}
        cell["safety_areas"] = [COWORKER]
        sequence["safety_area"] = COWORKER["name"]
    return cell


def _loads(cell_file: Path) -> bool:
    """The config takes the cell (every point within the arm's reach and clear of the tool's envelope)."""
    from cobotplan.errors import InputError
    from cobotplan.model.cell import load_cell

    try:
        load_cell(cell_file)
    except InputError:
        return False
    return True


ARM_DRAWS = 50  # cells drawn per armed cell before giving up on the seed


def _draw(rng: np.random.Generator, name: str, limits: dict, arm: bool, out: Path) -> tuple[dict, Path]:
    """A random cell written to out/<name>.yaml; armed, redrawn until the config takes it."""
    from cobotplan.output.files import write_atomic

    for _ in range(ARM_DRAWS if arm else 1):
        cell = random_cell(rng, name, limits, arm)
        cell_file = out / f"{name}.yaml"
        write_atomic(cell_file, yaml.safe_dump(cell, sort_keys=False))
        if not arm or _loads(cell_file):
            return cell, cell_file
    sys.exit(f"no cell of {ARM_DRAWS} drawn for {name} puts every point within the arm's reach")


def main(cells: int, seed: int, arm: bool = False) -> None:
    out_root = ARM_OUT if arm else OUT
    rngs = [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(cells)]
    print(f"{cells} random cells (seed {seed}{', the Gen3 and a coworker' if arm else ''}), `compare --rrt` each "
          "(2-core machine; wall = the whole command)")
    print(f"  {'cell':9} {'limits':6} {'obst.':>5} {'optimal':>8} {'rrt*+sc':>8} {'estimate':>9} {'gap est.':>9} "
          f"{'worst move':>17} {'its bends':>10} {'slower than rrt*+sc':>20} {'verified':>9} {'wall':>7}"
          + (f" {'slowed for the arm':>19} {'arm follows none':>17}" if arm else ""))
    gaps, losses, slowed_moves, unfollowed_moves, starred = [], 0, 0, 0, False
    for k, rng in enumerate(rngs):
        fast = k % 2 == 1
        cell, cell_file = _draw(rng, f"random{k}", FAST if fast else SLOW, arm, out_root)
        out = out_root / cell["name"]
        summary, wall = compare_cell(cell_file, out)
        rows = report_rows(out)
        optimal = {r["move"]: r for r in rows if r["method"] == "optimal"}
        # a baseline the tool or the arm cannot follow beats nothing
        shortcut = {r["move"]: float(r["time_s"]) for r in rows
                    if r["method"] == "rrtstar+shortcut" and r["feasible"] == "true"}
        lost = [m for m, r in optimal.items() if float(r["time_s"]) > shortcut.get(m, np.inf) + 1e-9]
        losses += len(lost)
        estimate = sum(float(r["route_estimate_s"]) for r in optimal.values())
        worst = max(optimal.values(), key=lambda r: float(r["gap_to_estimate_pct"]))
        gaps += [float(r["gap_to_estimate_pct"]) for r in optimal.values()]
        slowed = [m for m, r in optimal.items() if "slowed" in r["outcome"]]
        unfollowed = [m for m, r in optimal.items() if r["outcome"].startswith("arm-infeasible")]
        slowed_moves, unfollowed_moves = slowed_moves + len(slowed), unfollowed_moves + len(unfollowed)
        cycle = summary["cycle_time_s"]
        starred |= not summary["all_feasible"].get("rrtstar+shortcut", True)
        print(f"  {cell['name']:9} {'fast' if fast else 'slow':6} {len(cell['obstacles']):5d} {cycle['optimal']:8.3f} "
              f"{cycle.get('rrtstar+shortcut', float('nan')):8.3f}"
              f"{' ' if summary['all_feasible'].get('rrtstar+shortcut', True) else '*'}{estimate:8.3f} "
              f"{100 * (cycle['optimal'] / estimate - 1):8.2f}% "
              f"{worst['move'] + ' ' + format(float(worst['gap_to_estimate_pct']), '.2f') + '%':>17} "
              f"{float(worst['bend_cost_pct']):9.2f}% "
              f"{', '.join(lost) or 'none':>20} {str(summary['verification']['passed']):>9} {wall:6.1f}s"
              + (f" {', '.join(slowed) or 'none':>19} {', '.join(unfollowed) or 'none':>17}" if arm else ""))
    finite = [g for g in gaps if np.isfinite(g)]
    print(f"  moves: {len(gaps)}, median gap to estimate {np.median(finite):.2f} %, worst {max(finite):.2f} %, "
          f"slower than RRT* + shortcut: {losses}"
          + (f", slowed for the arm: {slowed_moves}, the arm follows no route: {unfollowed_moves}" if arm else ""))
    if starred:
        print("  * not every move of it feasible (the tool or the arm cannot follow it): its cycle is no baseline")


if __name__ == "__main__":
    flags = {a for a in sys.argv[1:] if a.startswith("--")}
    if flags - {"--arm"}:
        sys.exit("usage: python benchmarks/random_cells.py [CELLS] [SEED] [--arm]")
    numbers = [int(a) for a in sys.argv[1:] if not a.startswith("--")]
    main(numbers[0] if numbers else 8, numbers[1] if len(numbers) > 1 else 1, "--arm" in flags)
