"""`cobotplan compare`: the optimal cycle against manual moves and RRT*, through the same machinery.

Every method gets the same limits, profiler, collision model and margins, and
every trajectory goes through the same setpoint verifier. The optimised moves
come from the results cache when their cell and settings match; otherwise
they are optimised first.
"""
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cobotplan.output import paper
from cobotplan.baselines.fit import BaselineRun, baseline_run
from cobotplan.baselines.rrt import RRTQuery, RRTSettings, plan_all
from cobotplan.model.cell import Cell
from cobotplan.output.files import table_csv, write_atomic, write_json
from cobotplan.jobs.optimize import BatchOptions, optimise_cells
from cobotplan.profile.setpoints import COLUMNS
from cobotplan.profile.shapes import ProfileShape, motion_indicators, shaped_trajectory
from cobotplan.output.quality import path_length, smoothness_deg
from cobotplan.output.report import fmt_value, manual_outcome, method_row, sequence_totals, trajectory_file
from cobotplan.jobs.verify import verify_files

METHODS = ("optimal", "manual", "rrtstar", "rrtstar+shortcut")
COMPARE_COLUMNS = ("move", "method", "time_s", "length_m", "smoothness_deg", "min_clearance_m", "evaluations",
                   "wall_s", "feasible", "waypoint_length_m", "waypoint_smoothness_deg", "outcome")


@dataclass(frozen=True)
class CompareOptions:
    rrt: bool = False
    jobs: int = 2
    figures: bool = True
    timing: bool = True
    shape_move: str | None = None   # the move of the Table 3 analogue (default: the first curved one)


def rrt_seed(root: int, move_index: int) -> int:
    """OMPL's seed for move k: its own stream, apart from the optimiser's children (k,)."""
    return int(np.random.SeedSequence(root, spawn_key=(move_index, 1)).generate_state(1)[0]) | 1


def _row(move, method, traj, report, evaluations, wall_s, feasible, outcome, waypoints=None) -> dict:
    """report.method_row plus feasibility and, for manual, Table 2's measures over the waypoints."""
    row = method_row(move, method, traj, report, evaluations, wall_s, outcome)
    row["feasible"] = bool(feasible)
    row["waypoint_length_m"] = path_length(waypoints) if waypoints is not None else float("nan")
    row["waypoint_smoothness_deg"] = smoothness_deg(waypoints) if waypoints is not None else float("nan")
    return row


def _fmt(value) -> str:
    return fmt_value(value).replace(",", ";")  # a CSV cell


def run_compare(cell: Cell, out: Path, runner, options: CompareOptions, view=None) -> dict:
    out = Path(out)
    run = optimise_cells([(cell, out)], runner, BatchOptions(figures=options.figures, timing=options.timing),
                         view)[0]
    moves = {m.name: m for m in cell.moves}
    rows, trajectories = [], {}
    for p in run.plans:
        rows.append(_row(p.move, "optimal", p.trajectory, p.verification, p.evaluations, p.wall_s, p.feasible,
                         p.outcome))
        trajectories[("optimal", p.move)] = p.trajectory
        manual_ok = bool(p.manual_verification and p.manual_verification.ok)
        rows.append(_row(p.move, "manual", p.manual, p.manual_verification, 0, 0.0, manual_ok, manual_outcome(p),
                         moves[p.move].route))
        trajectories[("manual", p.move)] = p.manual
    rrt_cfg = cell.config.rrt
    if options.rrt:
        settings = RRTSettings(rrt_cfg.iterations, rrt_cfg.range_m, rrt_cfg.goal_bias, rrt_cfg.resolution_m)
        root = cell.config.optimizer.seed if rrt_cfg.seed is None else rrt_cfg.seed
        queries = [RRTQuery(m.name, m.start, m.end, cell.bounds, m.keepouts.kinds, m.keepouts.params,
                            m.keepouts.margins, settings, rrt_seed(root, k)) for k, m in enumerate(cell.moves)]
        results = {r.move: r for r in plan_all(queries, options.jobs)}
        for m in cell.moves:
            r = results[m.name]
            for method, waypoints in (("rrtstar", r.waypoints), ("rrtstar+shortcut", r.shortcut)):
                b: BaselineRun = baseline_run(method, m, waypoints, cell.bounds, r.iterations, r.wall_s,
                                              failure=r.message)
                rows.append(_row(m.name, method, b.trajectory, b.verification, r.iterations, r.wall_s, b.feasible,
                                 b.outcome))
                trajectories[(method, m.name)] = b.trajectory
    if not options.timing:
        for r in rows:
            r["wall_s"] = ""
    cdir = out / "compare"
    for method in METHODS:  # a method not run this time leaves no stale trajectories behind
        if method not in {m for m, _ in trajectories} and (cdir / "trajectories" / method).is_dir():
            for f in (cdir / "trajectories" / method).glob("*.csv"):
                f.unlink()
    written = []
    for (method, move), traj in sorted(trajectories.items()):
        if traj is not None and method != "optimal":
            f = cdir / "trajectories" / method / f"{move}.csv"
            write_atomic(f, table_csv(COLUMNS, traj.table()))
            written.append(f)
        elif traj is None:
            (cdir / "trajectories" / method / f"{move}.csv").unlink(missing_ok=True)
    optimal_files = [trajectory_file(out, p.move) for p in run.plans if p.trajectory is not None]
    verification = verify_files(optimal_files + written, cell)
    failures = {k: v.failures() for k, v in verification.items() if not v.ok}
    # a manual route that collides is reported, and counted as a failed baseline, never as a pass
    manual_collisions = [r["move"] for r in rows if r["method"] == "manual" and not r["feasible"]]
    expected_failures = {k for k in failures if any(k == f"{m} (manual)" for m in manual_collisions)}
    methods = [m for m in METHODS if any(r["method"] == m for r in rows)]
    totals = sequence_totals(rows, cell)
    cycle = {m: sum(t.values()) for m, t in totals.items()}
    reductions = {m: 100.0 * (1.0 - cycle["optimal"] / cycle[m]) for m in methods if m != "optimal"}
    table3 = _table3(cell, run, options.shape_move)
    summary = {
        "cell": cell.name, "cell_hash": cell.fingerprint(), "optimal_reused_from_cache": list(run.cached),
        "methods": methods, "sequences": totals, "cycle_time_s": cycle, "reduction_pct": reductions,
        "paper": {"cycle_time_s": paper.CYCLE_S, "reduction_pct": paper.REDUCTION_PCT},
        "all_feasible": {m: all(r["feasible"] for r in rows if r["method"] == m) for m in methods},
        "verification": {"passed": not (set(failures) - expected_failures), "trajectories": len(verification),
                         "failures": failures},
        "rrt": cell.config.rrt.model_dump() if options.rrt else None,
        "table3": table3,
    }
    csv = ",".join(COMPARE_COLUMNS) + "\n" + "".join(",".join(_fmt(r[c]) for c in COMPARE_COLUMNS) + "\n"
                                                     for r in rows)
    write_atomic(cdir / "report.csv", csv)
    write_atomic(cdir / "table3.csv", _table3_csv(table3))
    write_json(cdir / "summary.json", summary)
    write_atomic(cdir / "report.md", _markdown(cell, rows, summary))
    if options.figures:
        _figures(cell, cdir / "figures", trajectories)
    summary["rows"] = rows
    return summary


def _table3(cell: Cell, run, shape_move: str | None) -> dict:
    """Default move: the first whose optimal path curves (a manual route with waypoints), else the first."""
    if shape_move is None:
        curved = [m.name for m in cell.moves if m.waypoints.size]
        shape_move = curved[0] if curved else run.plans[0].move
    plan = next((p for p in run.plans if p.move == shape_move), None)
    if plan is None or plan.control_points is None:
        return {}
    from cobotplan.path.bspline import BSpline

    move = next(m for m in cell.moves if m.name == plan.move)
    order = cell.config.spline.order
    path = BSpline(plan.control_points, order) if plan.control_points.shape[0] >= order \
        else BSpline.through(plan.control_points)
    shapes = {}
    for shape in ProfileShape:
        traj = shaped_trajectory(path, move.limits, shape)
        shapes[shape.value] = {"duration_s": traj.duration, **motion_indicators(traj)}
    return {"move": plan.move, "shapes": shapes}


def _table3_csv(table3: dict) -> str:
    lines = ["move,indicator,profile,vel_mm_s,acc_mm_s2,jerk_mm_s3,paper_vel_mm_s,paper_acc_mm_s2,paper_jerk_mm_s3"]
    for shape, ind in table3.get("shapes", {}).items():
        for k in ("max", "S"):
            ours = [ind[f"{k}_{q}"] for q in ("vel_mm_s", "acc_mm_s2", "jerk_mm_s3")]
            theirs = paper.TABLE3[(k, shape)]
            lines.append(",".join([table3["move"], k, shape] + [f"{x:.6g}" for x in ours + list(theirs)]))
    return "\n".join(lines) + "\n"


def _markdown(cell: Cell, rows, summary) -> str:
    c, red = summary["cycle_time_s"], summary["reduction_pct"]
    pc, pr = paper.CYCLE_S, paper.REDUCTION_PCT
    lines = [f"# {cell.name}: optimal against the baselines", "",
             "Same limits, profiler, collision model and margins for every method; every trajectory "
             "re-checked at its setpoints by `cobotplan verify`: "
             + ("**passed**." if summary["verification"]["passed"] else "**FAILED**."), "",
             "| method | cycle [s] | optimal shorter by | the paper's cycle [s] | the paper's reduction |",
             "|---|---|---|---|---|"]
    for m in summary["methods"]:
        ours = f"{red[m]:.2f} %" if m in red else "-"
        theirs = f"{pr[m]:.2f} %" if m in pr else "-"
        lines.append(f"| {m} | {c[m]:.3f} | {ours} | {pc.get(m, float('nan')):.1f} | {theirs} |")
    lines += ["", "| " + " | ".join(COMPARE_COLUMNS) + " |", "|" + "---|" * len(COMPARE_COLUMNS)]
    lines += ["| " + " | ".join(_fmt(r[k]) for k in COMPARE_COLUMNS) + " |" for r in rows]
    t3 = summary["table3"]
    if t3:
        lines += ["", f"## Profile shapes on {t3['move']} (Table 3 analogue; ours from setpoint differences, "
                      "the paper's measured on a Kinova Gen3)", "",
                  "| profile | duration [s] | max v [mm/s] | max a [mm/s^2] | max j [mm/s^3] | S v | S a | S j | "
                  "paper max v | paper max a | paper max j |", "|---|---|---|---|---|---|---|---|---|---|---|"]
        for shape, ind in t3["shapes"].items():
            p = paper.TABLE3[("max", shape)]
            lines.append(f"| {shape} | {ind['duration_s']:.3f} | {ind['max_vel_mm_s']:.2f} | {ind['max_acc_mm_s2']:.2f} "
                         f"| {ind['max_jerk_mm_s3']:.2f} | {ind['S_vel_mm_s']:.3f} | {ind['S_acc_mm_s2']:.3f} | "
                         f"{ind['S_jerk_mm_s3']:.2f} | {p[0]} | {p[1]} | {p[2]} |")
    return "\n".join(lines) + "\n"


def _figures(cell: Cell, fig_dir: Path, trajectories: dict) -> None:
    from cobotplan.output.figures import plot_cell, plot_kinematics

    for move in [m.name for m in cell.moves]:
        per = {meth: tr for (meth, mv), tr in trajectories.items() if mv == move and tr is not None}
        if not per:
            continue
        plot_cell(cell, {k: tr.xyz[::20] for k, tr in per.items()}, fig_dir / f"{move}_paths.png",
                  title=f"{cell.name} {move}: every method")
        plot_kinematics(per, fig_dir / f"{move}_kinematics.png")
