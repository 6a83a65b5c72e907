"""The zoo of hard cells (configs/zoo/): per cell, side by side in one run, the optimal cycle, RRT* +
shortcut and manual, the straight-line lower bound and the route estimate, and the gaps.

Each cell runs `cobotplan compare CELL --rrt` (the optimum knows RRT*'s routes) into results/zoo/<cell>,
timed end to end on this machine (2 cores). Targets (issue 13): every cell within 2 % of its route
estimate, no move worse than 3 % above its estimate, no move slower than RRT* + shortcut, every
trajectory verified, at most 60 s wall per cell.

Beside them stands an independent reference: each move's minimum time under the same limits, solved as an
optimal-control problem (benchmarks/ocp_gap.py) by a method that uses none of our spline, search or
profiler. Its gap to the route estimate is what the limits make the turns cost, which the estimate (a
straight move) cannot see.
"""
import json
import subprocess
import sys
import time
from pathlib import Path

ZOO = Path("configs/zoo")
MOVE_TARGET_PCT = 3.0  # issue 13: no move more than this above its route estimate
sys.path.insert(0, str(Path(__file__).resolve().parent))
from ocp_gap import ocp_times  # noqa: E402 - the optimal-control reference, beside this script


def compare_cell(cell: Path, out: Path) -> tuple[dict, float]:
    import shutil

    from cobotplan.output.layout import ResultsLayout

    shutil.rmtree(ResultsLayout(out).cache, ignore_errors=True)  # time the whole computation, not a cache hit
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

    from cobotplan.output.layout import ResultsLayout

    with open(ResultsLayout(out).compare_report_csv) as fh:
        return list(csv.DictReader(fh))


def main() -> None:
    cells = sorted(ZOO.glob("*.yaml"))
    print(f"the zoo: {len(cells)} cells, `compare --rrt` each (2-core machine; wall = the whole command)")
    head = (f"  {'cell':12} {'optimal':>8} {'rrt*+sc':>8} {'manual':>8} {'bound':>8} {'estimate':>9} "
            f"{'gap bound':>10} {'gap est.':>9} {'worst move':>18} {'its bends':>10} {'verified':>9} {'wall':>7} "
            f"{'ocp':>8} {'ocp/est.':>9} {'opt/ocp':>8}")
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
        ocp_by_move = ocp_times(cell, out, [r["move"] for r in rows])
        ocp = sum(ocp_by_move.values())
        above = [r for r in rows if float(r["gap_to_estimate_pct"]) > MOVE_TARGET_PCT]
        print(f"  {cell.stem:12} {cycle['optimal']:8.3f} {cycle.get('rrtstar+shortcut', float('nan')):8.3f} "
              f"{cycle['manual']:8.3f} {bound:8.3f} {estimate:9.3f} {100 * (cycle['optimal'] / bound - 1):9.2f}% "
              f"{100 * (cycle['optimal'] / estimate - 1):8.2f}% "
              f"{worst['move'] + ' ' + format(float(worst['gap_to_estimate_pct']), '.2f') + '%':>18} "
              f"{float(worst['bend_cost_pct']):9.2f}% "
              f"{str(summary['verification']['passed']):>9} {wall:6.1f}s "
              f"{ocp:8.3f} {100 * (ocp / estimate - 1):8.2f}% {100 * (cycle['optimal'] / ocp - 1):7.2f}%")
        for r in above:  # where a move misses the target, what the limits allow on that move
            time_s, est, ref = float(r["time_s"]), float(r["route_estimate_s"]), ocp_by_move[r["move"]]
            print(f"    {r['move']}: optimal {time_s:.3f} s, {100 * (time_s / est - 1):.2f} % above its estimate "
                  f"{est:.3f} s; ocp {ref:.3f} s, {100 * (ref / est - 1):.2f} % above it")
    print("  its bends: the worst move's time over a straight move as long as its path (the rest of its gap is "
          "its extra length over the route)")
    print("  ocp: the moves' minimum times under the same limits as an optimal-control problem (IPOPT, local, "
          "from the optimum's and RRT* + shortcut's trajectories; nan: no solve converged clear)")
    print(f"  worst move above its estimate: {worst_all:.2f} % (target <= {MOVE_TARGET_PCT:g} %); "
          "cell targets: gap est. <= 2 %, "
          "optimal <= rrt*+sc, wall <= 60 s")


if __name__ == "__main__":
    main()
