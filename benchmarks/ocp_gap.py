"""How close each optimised move comes to an independent optimum: the move's minimum time under the same
limits, solved as an optimal-control problem (tests/ocp_reference.py: CasADi and IPOPT) without our
spline, search or profiler, started from the optimum's and (after `compare --rrt`) RRT* + shortcut's
trajectories. The solve is local and does not model the arm's joints: a reference, not a proof.
Beside it, `along ours` is the minimum time along the optimum's own path under the same limits (a
jerk-limited time-optimal parameterisation): optimal over it is what the profiler's timing gives away,
it over the optimal control what the path's shape does.

    python benchmarks/ocp_gap.py results/paper_cell configs/paper_cell.yaml
(after `make run` or `make compare`; `make zoo` prints the same per cell).

    python benchmarks/ocp_gap.py results/zoo/u_detour configs/zoo/u_detour.yaml --starts U1-2
prints one move's solve from every start there is: the two above, the manual route, and the optimum
with its height swung by 5 or 15 cm, up or down, in one or two waves (a path that leaves the plane).
"""
import csv
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
OCP_GUESSES = ("optimal", "rrtstar+shortcut")  # the trajectories each optimal-control solve starts from


def cell_and_move(cell_file: Path, move_name: str):
    from cobotplan.model.cell import load_cell

    cell = load_cell(cell_file)
    return cell, next(m for m in cell.moves if m.name == move_name)


def ocp_move(cell_file: Path, out: Path, move_name: str) -> float:
    """The optimal-control reference time of one move [s] (nan: no solve converged clear)."""
    from ocp_reference import Guess, best_of

    from cobotplan.output.layout import ResultsLayout

    cell, move = cell_and_move(cell_file, move_name)
    files = [ResultsLayout(out).trajectory(move_name, method) for method in OCP_GUESSES]
    best = best_of(move, cell.config.bounds, [Guess.from_csv(f) for f in files if f.exists()])
    return best.time_s if best is not None else float("nan")


def ocp_times(cell_file: Path, out: Path, moves: list[str]) -> dict[str, float]:
    """Per move, the optimal-control reference time, two moves at a time (one per core)."""
    from joblib import Parallel, delayed

    times = Parallel(n_jobs=2)(delayed(ocp_move)(cell_file, out, m) for m in moves)
    return dict(zip(moves, times))


SWINGS_M, WAVES = (0.05, 0.15, -0.15), (1, 2)


def every_start(cell_file: Path, out: Path, move_name: str) -> None:
    """One move solved from each start in turn, and what each converged to."""
    from dataclasses import replace

    import numpy as np
    from ocp_reference import Guess, minimum_time

    from cobotplan.output.layout import ResultsLayout

    cell, move = cell_and_move(cell_file, move_name)
    optimal = Guess.from_csv(ResultsLayout(out).trajectory(move_name))
    starts = {"optimal": optimal}
    for method in ("rrtstar+shortcut", "manual"):
        f = ResultsLayout(out).trajectory(move_name, method)
        if f.exists():
            starts[method] = Guess.from_csv(f)
    phase = optimal.t / optimal.t[-1]
    for swing in SWINGS_M:
        for waves in WAVES:
            xyz = optimal.xyz + np.outer(swing * np.sin(np.pi * waves * phase), [0.0, 0.0, 1.0])
            starts[f"optimal, height {swing:+.2f} m x {waves}"] = replace(optimal, xyz=xyz)
    for label, guess in starts.items():
        res = minimum_time(move, cell.config.bounds, guess)
        clear = move.keepouts.clearance(res.xyz).min()
        print(f"  {move_name} from {label:32} {guess.t[-1]:8.3f} s -> {res.time_s:8.4f} s ({res.status}; "
              f"{res.length_m:.4f} m, height span {np.ptp(res.xyz[:, 2]):.4f} m, clearance {clear:+.1e} m)")


def along_ours(cell_file: Path, out: Path, move_name: str) -> float:
    """The minimum time along the optimum's own path [s] (nan: the solve did not converge)."""
    from ocp_reference import Guess, along_path

    from cobotplan.output.report import reported_path
    from cobotplan.output.layout import ResultsLayout

    cell, move = cell_and_move(cell_file, move_name)
    path = reported_path(out, move_name, cell.config.spline.order)
    res = along_path(path, move.limits, Guess.from_csv(ResultsLayout(out).trajectory(move_name)))
    return res.time_s if res.converged else float("nan")


def main(out: Path, cell_file: Path) -> None:
    from cobotplan.output.layout import ResultsLayout

    with open(ResultsLayout(out).report_csv) as fh:
        rows = [r for r in csv.DictReader(fh) if r["method"] == "optimal" and r["time_s"]]
    ref = ocp_times(cell_file, out, [r["move"] for r in rows])
    print(f"  {'move':8} {'optimal':>8} {'along':>8} {'ocp':>8} {'opt/along':>10} {'opt/ocp':>8} {'estimate':>9} "
          f"{'ocp/est.':>9}")
    for r in rows:
        t, est, o = float(r["time_s"]), float(r["route_estimate_s"]), ref[r["move"]]
        along = along_ours(cell_file, out, r["move"])
        print(f"  {r['move']:8} {t:8.3f} {along:8.3f} {o:8.3f} {100 * (t / along - 1):9.2f}% {100 * (t / o - 1):7.2f}% "
              f"{est:9.3f} {100 * (o / est - 1):8.2f}%")
    total, total_ref = sum(float(r["time_s"]) for r in rows), sum(ref.values())
    print(f"  {'cycle':8} {total:8.3f} {'':8} {total_ref:8.3f} {'':10} {100 * (total / total_ref - 1):7.2f}%")
    print("  along: the minimum time along the optimum's own path; ocp: the optimal control, free to change the path")


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[3] == "--starts":
        every_start(Path(sys.argv[2]), Path(sys.argv[1]), sys.argv[4])
    else:
        main(Path(sys.argv[1]), Path(sys.argv[2]))
