"""`cobotplan compare`: the optimal cycle against manual moves and RRT*, through the same machinery.

Every method gets the same limits, profiler, collision model and margins, and
every trajectory goes through the same setpoint verifier. With an arm, every baseline's routes are
followed, slowed and chained in joint space as the optimum's are (planning.arm.chain.follow_routes), so
each method's cycle is one the arm could run. The optimised moves
come from the results cache when their cell and settings match; otherwise
they are optimised first.
"""
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from cobotplan.baselines.fit import BaselineRun, baseline_run
from cobotplan.baselines.rrt import RRTQuery, RRTSettings, plan as plan_rrt
from cobotplan.batch.runners import fresh_process_map
from cobotplan.errors import InputError
from cobotplan.jobs.animate import write_cycle_page
from cobotplan.jobs.optimize import BatchOptions, optimise_cells
from cobotplan.jobs.verify import VerifiedFile, verify_files
from cobotplan.model.cell import Cell
from cobotplan.output import paper
from cobotplan.output.compare_report import write_compare_figures, write_compare_reports
from cobotplan.output.files import table_csv, write_atomic
from cobotplan.output.layout import METHODS, RRT_METHODS, Method, ResultsLayout
from cobotplan.output.results_dir import results_lock, results_session
from cobotplan.output.quality import path_length, smoothness_deg
from cobotplan.output.report import (
    manual_outcome,
    method_row,
    pose_jumps,
    sequence_totals,
    verification_summary,
    with_arm,
    with_bend_cost,
    with_bounds,
    write_joints_table,
)
from cobotplan.planning.arm.chain import follow_routes
from cobotplan.planning.results import Candidate, MovePlan, Outcome, Verified, slowed_text
from cobotplan.jobs.simulate import table3_move
from cobotplan.output.summary import CompareSummary, ReportRow, ShapeIndicators, Table3
from cobotplan.profile.setpoints import COLUMNS
from cobotplan.profile.shapes import ProfileShape, motion_indicators, shaped_trajectory

# how retime re-times each baseline's route when the arm needs it slowed: the manual route stops at every
# waypoint, an RRT* route is a polyline timed through its interpolating cubic like a known route
BASELINE_OUTCOMES = {Method.MANUAL: Outcome.FALLBACK_MANUAL, Method.RRTSTAR: Outcome.FALLBACK_KNOWN,
                     Method.RRTSTAR_SHORTCUT: Outcome.FALLBACK_KNOWN}


@dataclass(frozen=True, kw_only=True)
class CompareOptions:
    rrt: bool = False
    jobs: int = 2
    figures: bool = True
    timing: bool = True
    shape_move: str | None = None   # the move of the Table 3 analogue (default: the first curved one)
    simulate: bool = True           # Table 3 from the simulated arm too (with an arm and the sim extra)


@dataclass(frozen=True)
class CompareRun:
    summary: CompareSummary
    rows: list[ReportRow]
    removed: tuple[str, ...] = ()  # files of the previous comparison that this one no longer writes, removed

    @property
    def ok(self) -> bool:
        return self.summary.ok


def rrt_seed(root: int, move_index: int) -> int:
    """OMPL's seed for move k: its own stream, apart from the optimiser's children (k,)."""
    return int(np.random.SeedSequence(root, spawn_key=(move_index, 1)).generate_state(1)[0]) | 1


def _row(move, method, traj, report, *, evaluations, wall_s, feasible, outcome, waypoints=None) -> ReportRow:
    """report.method_row plus feasibility and, for manual, Table 2's measures over the waypoints."""
    row = method_row(move, method, traj, report, evaluations=evaluations, wall_s=wall_s, outcome=outcome)
    row.feasible = bool(feasible)
    if waypoints is not None:
        row.waypoint_length_m = path_length(waypoints)
        row.waypoint_smoothness_deg = smoothness_deg(waypoints)
    return row


def run_compare(cell: Cell, out: Path, runner, options: CompareOptions, view=None) -> CompareRun:
    """The comparison, with the results directory held for the whole run."""
    if options.shape_move is not None and options.shape_move not in {m.name for m in cell.moves}:
        raise InputError("--shape-move", options.shape_move, "no such move in the cell")
    with results_lock(out):
        return _compare(cell, Path(out), runner, options, view)


def _compare(cell: Cell, out: Path, runner, options: CompareOptions, view) -> CompareRun:
    """RRT* first: its shortcut routes become routes the optimiser knows (seeds and candidates), so the
    optimum is never slower than them; then the optimal moves, the manual rows and the RRT* rows."""
    wall = (lambda s: s) if options.timing else (lambda s: None)
    rrt_runs = _rrt(cell, options) if options.rrt else {}
    known = {m: (r.shortcut,) for m, r in rrt_runs.items() if r.shortcut is not None}
    run = optimise_cells([(cell, out)], runner, BatchOptions(figures=options.figures, timing=options.timing,
                                                             known_routes=known or None), view)[0]
    moves = {m.name: m for m in cell.moves}
    plans = {p.move: p for p in run.plans}
    baselines = _baselines(cell, run.plans, rrt_runs)
    # the arm along every baseline as along the optimum: from its start pose, slowed, chained
    arms = {method: follow_routes(cell.moves, {name: Candidate(BASELINE_OUTCOMES[method],
                                                               Verified(b.trajectory, b.waypoints, b.verification))
                                               for name, b in runs.items() if b.feasible}, cell.bounds)
            for method, runs in baselines.items()} if cell.arm is not None else {}
    jumps = {method: pose_jumps(cell, list(a.values())) for method, a in arms.items()}
    rows, trajectories, joints = [], {}, {}

    def add_baseline(b: BaselineRun, waypoints=None):
        arm = arms.get(b.method, {}).get(b.move)
        traj, verification, outcome = b.trajectory, b.verification, b.outcome
        if arm is not None and arm.feasible:
            traj, verification = arm.best.trajectory, arm.best.report
            outcome += _arm_notes(cell, arm, jumps[b.method].get(b.move))
        rows.append(with_bounds(_row(b.move, b.method, traj, verification, evaluations=b.planner_iterations,
                                     wall_s=wall(b.wall_s), feasible=b.feasible, outcome=outcome,
                                     waypoints=waypoints), plans[b.move]))
        trajectories[(b.method, b.move)] = traj
        manual = plans[b.move].manual
        if arm is None and b.method == Method.MANUAL and manual is not None and manual.arm is not None:
            arm = replace(plans[b.move], arm=manual.arm)   # the tool cannot take it: the arm along it as it is
        if arm is not None:
            joints[(b.method, b.move)] = arm.arm.joints
            with_arm(rows[-1], arm.arm.report)
            _arm_verdict(rows[-1], arm)

    for p in run.plans:
        rows.append(with_arm(with_bend_cost(with_bounds(_row(p.move, Method.OPTIMAL, p.trajectory,
                                                             p.best.report if p.best else None,
                                                             evaluations=p.search.evaluations,
                                                             wall_s=wall(p.search.wall_s), feasible=p.feasible,
                                                             outcome=p.outcome_text), p), p),
                             p.arm.report if p.arm else None))
        rows[-1].control_points = p.search.level
        trajectories[(Method.OPTIMAL, p.move)] = p.trajectory
        add_baseline(baselines[Method.MANUAL][p.move], waypoints=moves[p.move].route)
    for m in cell.moves:
        for method in RRT_METHODS:
            if m.name in baselines.get(method, {}):
                add_baseline(baselines[method][m.name])
    simulated = _simulated_table3(cell, out, options)
    with results_session(ResultsLayout(out).compare) as session:
        summary = _report(cell, out, run, rows, trajectories, joints, options, simulated)
    return CompareRun(summary, rows, tuple(session.removed))


def _simulated_table3(cell: Cell, out: Path, options: CompareOptions) -> str | None:
    """With an arm and the physics engine installed (the sim extra): Table 3 from the simulation, the shape
    move's optimum with each profile and each of the paper's items, in simulation/table3.csv (as simulate
    --table3 writes it); its path relative to out, or None."""
    if cell.arm is None or not options.simulate:
        return None
    try:
        import mujoco  # noqa: F401
    except ImportError:
        return None
    from cobotplan.jobs.simulate import simulated_table3
    from cobotplan.output.files import write_atomic
    from cobotplan.output.sim_report import table3_csv
    from cobotplan.simulate.servo import servo_settings

    layout = ResultsLayout(out)
    if not layout.control_points(table3_move(cell, options.shape_move).name).is_file():
        return None
    settings = servo_settings(cell.config.simulation, cell.arm, cell.items)
    rows = simulated_table3(cell, out, settings, options.jobs, options.shape_move)
    target = out / ResultsLayout.SIMULATION / "table3.csv"
    write_atomic(target, table3_csv(rows))
    return str(target.relative_to(out))


def _baselines(cell: Cell, plans, rrt_runs: dict) -> dict[str, dict[str, BaselineRun]]:
    """Per baseline method and move: its route as the tool takes it, verified (manual from the plans)."""
    out, routes = {Method.MANUAL: {}}, {m.name: m.route for m in cell.moves}
    for p in plans:
        ok = bool(p.manual and p.manual.verification.ok)
        out[Method.MANUAL][p.move] = BaselineRun(Method.MANUAL, p.move, ok, "verified" if ok else manual_outcome(p),
                                            p.manual.trajectory if p.manual else None,
                                            p.manual.verification if p.manual else None, routes[p.move])
    for m in cell.moves:
        r = rrt_runs.get(m.name)
        for method, waypoints in (() if r is None else zip(RRT_METHODS, (r.waypoints, r.shortcut))):
            out.setdefault(method, {})[m.name] = baseline_run(method, m, waypoints, cell.bounds, r.iterations,
                                                              r.wall_s, failure=r.message)
    return out


def _arm_notes(cell: Cell, arm, jump) -> str:
    """What the arm adds to a baseline's outcome: the slowing, and a pose change the chain could not avoid."""
    notes = f", {slowed_text(arm.stretch, arm.arm.capped)}" if arm.stretch > 1.0 else ""
    if jump is not None and jump.rad > cell.arm.max_joint_step_rad:
        notes += f"; the arm reconfigures {jump.joint} by {jump.rad:.3f} rad at rest before it"
    return notes


def _arm_verdict(row: ReportRow, arm: MovePlan) -> None:
    """A baseline the tool can take but the arm cannot follow is a failed baseline, its reason in the row
    (what slowing and other start poses met too, where they were tried)."""
    if row.feasible and not arm.arm.report.ok:
        row.feasible, row.outcome = False, f"arm-infeasible: {arm.failure or arm.arm.report.first_failure}"


def _report(cell: Cell, out: Path, run, rows, trajectories, joints, options: CompareOptions,
            table3_simulated: str | None = None) -> CompareSummary:
    layout = ResultsLayout(out)
    written = _write_trajectories(layout, trajectories, joints, cell.arm.joint_names if cell.arm else ())
    optimal_files = [layout.trajectory(p.move) for p in run.plans if p.trajectory is not None]
    verification = verify_files(optimal_files + written, cell)
    # a manual route that collides, or a baseline the arm cannot follow, is reported and counted as a failed
    # baseline, never as a pass
    failed_baselines = {(r.method, r.move) for r in rows if r.method != Method.OPTIMAL and not r.feasible
                        and (r.method == Method.MANUAL or r.outcome.startswith(Outcome.ARM_INFEASIBLE.value))}

    def expected(checked: VerifiedFile) -> bool:
        return (checked.method, checked.move) in failed_baselines

    methods = [m for m in METHODS if any(r.method == m for r in rows)]
    totals = sequence_totals(rows, cell)
    cycle = {m: sum(t.values()) for m, t in totals.items()}
    summary = CompareSummary(
        cell=cell.name, cell_file=str(cell.file) if cell.file else None, cell_hash=cell.fingerprint(), optimal_reused_from_cache=list(run.cached),
        methods=methods, sequences=totals, cycle_time_s=cycle,
        reduction_pct={m: 100.0 * (1.0 - cycle[Method.OPTIMAL] / cycle[m]) for m in methods if m != Method.OPTIMAL},
        paper={"cycle_time_s": paper.CYCLE_S, "reduction_pct": paper.REDUCTION_PCT}
        if paper.reproduces(m.name for m in cell.moves) else None,
        all_feasible={m: all(r.feasible for r in rows if r.method == m) for m in methods},
        verification=verification_summary(verification, expected),
        rrt=cell.config.rrt.model_dump() if options.rrt else None,
        table3=_table3(cell, run, options.shape_move),
        trajectories=[str(f.relative_to(out)) for f in written],
        failed_baselines=[str(v.file.relative_to(out)) for v in verification if expected(v)],
        table3_simulated=table3_simulated)
    write_compare_reports(layout, cell, rows, summary, options.figures)
    if options.figures:
        write_compare_figures(cell, layout.compare_figures, trajectories)
        write_cycle_page(out, layout.compare_cycle_page, METHODS)
    return summary


def _rrt(cell: Cell, options: CompareOptions) -> dict:
    """OMPL's RRT* (and its shortcut) per move, each query in a fresh process with its own seed."""
    rrt_cfg = cell.config.rrt
    settings = RRTSettings(iterations=rrt_cfg.iterations, range_m=rrt_cfg.range_m, goal_bias=rrt_cfg.goal_bias,
                           resolution_m=rrt_cfg.resolution_m)
    root = cell.config.optimizer.seed if rrt_cfg.seed is None else rrt_cfg.seed
    queries = [RRTQuery(m.name, m.start, m.end, cell.bounds, m.keepouts.kinds, m.keepouts.params,
                        m.keepouts.grid, m.keepouts.margins, settings, rrt_seed(root, k)) for k, m in enumerate(cell.moves)]
    # each query in a fresh process: OMPL seeds its generator once per process
    return {r.move: r for r in fresh_process_map(plan_rrt, queries, options.jobs)}


def _write_trajectories(layout: ResultsLayout, trajectories: dict, joints: dict,
                        joint_names: tuple[str, ...]) -> list[Path]:
    """compare/trajectories/<method>/<move>.csv for every baseline with a trajectory, and with an arm
    compare/joints/<method>/<move>.csv (the results session removes what an earlier run wrote for the others)."""
    written = []
    for (method, move), traj in sorted(trajectories.items()):
        if traj is not None and method != Method.OPTIMAL:
            f = layout.trajectory(move, method)
            write_atomic(f, table_csv(COLUMNS, traj.table()))
            if (method, move) in joints:
                write_joints_table(layout.joints(move, method), traj.t, joints[(method, move)], joint_names)
            written.append(f)
    return written


def _table3(cell: Cell, run, shape_move: str | None) -> Table3 | None:
    """Default move: the first whose optimal path curves (a manual route with waypoints), else the first."""
    shape_move = table3_move(cell, shape_move).name
    plan = next((p for p in run.plans if p.move == shape_move), None)
    if plan is None or plan.best is None:
        return None
    from cobotplan.path.bspline import BSpline

    move = next(m for m in cell.moves if m.name == plan.move)
    order = cell.config.spline.order
    best = plan.best
    path = BSpline(best.control_points, order, best.knots) if best.knots is not None \
        else BSpline.through(best.control_points)
    shapes = {}
    for shape in ProfileShape:
        traj = shaped_trajectory(path, move.limits, shape)
        shapes[shape.value] = ShapeIndicators(duration_s=traj.duration, **motion_indicators(traj))
    return Table3(move=plan.move, shapes=shapes)
