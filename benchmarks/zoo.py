"""The zoo of hard cells (configs/zoo/): per cell, side by side in one run, the optimal cycle, RRT* +
shortcut and manual, the straight-line lower bound and the route estimate, and the gaps.

Each cell runs `cobotplan compare CELL --rrt` (the optimum knows RRT*'s routes) into results/zoo/<cell>,
timed end to end on this machine (2 cores). Targets (issue 13): every cell within 2 % of its route
estimate, no move worse than 3 % above its estimate, no move slower than RRT* + shortcut, every
trajectory verified, at most 60 s wall per cell.
"""
import json
import subprocess
import sys
import time
from pathlib import Path

ZOO = Path("configs/zoo")


def compare_cell(cell: Path, out: Path) -> tuple[dict, float]:
    import shutil

    shutil.rmtree(out / ".cache", ignore_errors=True)  # time the whole computation, not a cache hit
    args = [sys.executable, "-m", "cobotplan", "compare", str(cell), "--rrt", "--results", str(out), "--no-figures",
            "--json"]
    started = time.perf_counter()
    res = subprocess.run(args, capture_output=True, text=True)
    wall = time.perf_counter() - started
    if res.returncode not in (0, 1):
        sys.exit(f"compare {cell} failed ({res.returncode}): {res.stderr[-800:]}")
    return json.loads(res.stdout), wall


def report_rows(out: Path) -> list[dict]:
    import csv

    with open(out / "compare" / "report.csv") as fh:
        return list(csv.DictReader(fh))


def main() -> None:
    cells = sorted(ZOO.glob("*.yaml"))
    print(f"the zoo: {len(cells)} cells, `compare --rrt` each (2-core machine; wall = the whole command)")
    head = (f"  {'cell':12} {'optimal':>8} {'rrt*+sc':>8} {'manual':>8} {'bound':>8} {'estimate':>9} "
            f"{'gap bound':>10} {'gap est.':>9} {'worst move':>18} {'its bends':>10} {'verified':>9} {'wall':>7}")
    print(head)
    worst_all = 0.0
    for cell in cells:
        out = Path("results/zoo") / cell.stem
        summary, wall = compare_cell(cell, out)
        rows = [r for r in report_rows(out) if r["method"] == "optimal"]
        bound = sum(float(r["lower_bound_s"]) for r in rows)
        estimate = sum(float(r["route_estimate_s"]) for r in rows)
        cycle = summary["cycle_time_s"]
        worst = max(rows, key=lambda r: float(r["gap_to_estimate_pct"]))
        worst_all = max(worst_all, float(worst["gap_to_estimate_pct"]))
        print(f"  {cell.stem:12} {cycle['optimal']:8.3f} {cycle.get('rrtstar+shortcut', float('nan')):8.3f} "
              f"{cycle['manual']:8.3f} {bound:8.3f} {estimate:9.3f} {100 * (cycle['optimal'] / bound - 1):9.2f}% "
              f"{100 * (cycle['optimal'] / estimate - 1):8.2f}% "
              f"{worst['move'] + ' ' + format(float(worst['gap_to_estimate_pct']), '.2f') + '%':>18} "
              f"{float(worst['bend_cost_pct']):9.2f}% "
              f"{str(summary['verification']['passed']):>9} {wall:6.1f}s")
    print("  its bends: the worst move's time over a straight move as long as its path (the rest of its gap is "
          "its extra length over the route)")
    print(f"  worst move above its estimate: {worst_all:.2f} % (target <= 3 %); cell targets: gap est. <= 2 %, "
          "optimal <= rrt*+sc, wall <= 60 s")


if __name__ == "__main__":
    main()
