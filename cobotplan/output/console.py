"""Rich console output (tables and summaries); no computation here."""
from dataclasses import replace

from rich.console import Console
from rich.markup import escape
from rich.table import Table

from cobotplan.output import paper

console = Console(stderr=False)
err_console = Console(stderr=True)


def profile_summary(s) -> None:
    """A ProfileSummary."""
    t = Table(title="profile", show_header=False)
    for label, value in (("duration [s]", f"{s.duration_s:.3f}"), ("length [m]", f"{s.length_m:.6f}"),
                         ("peak v [m/s]", f"{s.peak_v_m_s:.6f}"), ("peak a [m/s^2]", f"{s.peak_a_m_s2:.6f}"),
                         ("peak j [m/s^3]", f"{s.peak_j_m_s3:.6f}"), ("feedrate error", f"{s.feedrate_error:.2e}"),
                         ("planner status", s.status), ("segmentation", s.segmentation),
                         ("setpoints verified", str(s.verified))):
        t.add_row(label, value)
    console.print(t)
    if s.critical_points:
        c = Table(title="critical points")
        for col in ("s [m]", "V_lim [m/s]", "binding"):
            c.add_column(col)
        for p in s.critical_points:
            c.add_row(f"{p.s_m:.6f}", f"{p.v_lim_m_s:.6f}", p.binding)
        console.print(c)
    if s.stops_s_m:
        console.print("stops at the cusps at s = " + ", ".join(f"{x:.6f}" for x in s.stops_s_m) + " m")
    runs = _segment_runs(s.segments)
    title = "segments" if len(runs) == len(s.segments) else "segments (consecutive ones that bind alike merged)"
    g = Table(title=title)
    for col in ("s start [m]", "s end [m]", "v start", "v peak", "v end [m/s]", "time [s]", "binds", "count"):
        g.add_column(col)
    for seg, count in runs:
        g.add_row(*(f"{v:.4f}" for v in (seg.s_start_m, seg.s_end_m, seg.v_start_m_s, seg.v_peak_m_s, seg.v_end_m_s,
                                          seg.duration_s)), seg.binding, str(count))
    console.print(g)
    for failure in s.verification_failures:
        err_console.print(f"[red]verification failed:[/red] {failure}")


MAX_SEGMENT_ROWS = 24


def _segment_runs(segments: list) -> list[tuple]:
    """The segments (SegmentSummary), or, when there are too many to read (a grid plan has one per cell),
    runs of consecutive segments with the same binding limit merged into one row."""
    if len(segments) <= MAX_SEGMENT_ROWS:
        return [(seg, 1) for seg in segments]
    runs: list[tuple] = []
    for seg in segments:
        if runs and runs[-1][0].binding == seg.binding:
            last, count = runs[-1]
            runs[-1] = (replace(last, s_end_m=seg.s_end_m, v_end_m_s=seg.v_end_m_s,
                                v_peak_m_s=max(last.v_peak_m_s, seg.v_peak_m_s),
                                duration_s=last.duration_s + seg.duration_s), count + 1)
        else:
            runs.append((seg, 1))
    return runs


class BatchProgress:
    """Live table: one row per move with its stage, iterations, best time and feasibility."""

    def __init__(self, quiet: bool = False):
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
        from rich.table import Column

        self.live = Progress(TextColumn("{task.description}", table_column=Column(no_wrap=True, min_width=16)), BarColumn(bar_width=24),
                                 TextColumn("{task.completed:>6.0f}/{task.total:<6.0f}"),
                                 TextColumn("{task.fields[state]}"), TimeElapsedColumn(),
                                 console=err_console, disable=quiet, transient=False)
        self.rows: dict[str, int] = {}
        self.shown = False

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return self.live.__exit__(*exc) if self.shown else False

    def started(self, tasks, cached) -> None:
        """The display starts with the first rows: a run refused before it (bad input, a held results
        directory) prints its one line only."""
        if not self.shown:
            self.live.__enter__()
            self.shown = True
        for t in tasks:
            self.rows[t.label] = self.live.add_task(t.label, total=t.settings.iterations,
                                                        state="cached" if t.key in cached else "queued")

    def progress(self, label, stage, nit, total, best, feasible) -> None:
        row = self.rows.get(label)
        if row is not None:
            best_text = f"best {best:.3f} s" if feasible else "[red]no feasible path yet[/red]"
            self.live.update(row, completed=nit, total=total, state=f"{stage}: {best_text}")

    def finished(self, task, plan) -> None:
        row = self.rows[task.label]
        colour = "green" if plan.feasible else "red"
        text = f"{plan.time_s:.3f} s" if plan.feasible else "no path"
        self.live.update(row, completed=task.settings.iterations, total=task.settings.iterations,
                             state=f"[{colour}]{text} ({escape(plan.outcome_text)})[/{colour}], {plan.search.iterations} cycles, "
                                   f"{plan.search.evaluations} evaluations")


def removed_note(directory, removed) -> None:
    """Say which files of an earlier run were removed because this run no longer writes them."""
    if removed:
        shown = ", ".join(removed[:6]) + (f" and {len(removed) - 6} more" if len(removed) > 6 else "")
        err_console.print(f"removed {len(removed)} file(s) of an earlier run from {escape(str(directory))} "
                          f"that this run no longer writes: {escape(shown)}", highlight=False, soft_wrap=True)


def summary_table(summary) -> None:
    """A CellSummary."""
    t = Table(title=f"{summary.cell}: optimised moves")
    for col in ("move", "time [s]", "manual [s]", "outcome", "verified"):
        t.add_column(col)
    for name, m in summary.moves.items():
        manual = "-" if m.manual_time_s is None else \
            f"{m.manual_time_s:.3f}" + ("" if m.manual_ok else " [red](not feasible)[/red]")
        t.add_row(name, f"{m.time_s:.3f}", manual, m.outcome, str(m.verified))
    console.print(t)
    console.print(f"cycle: {summary.cycle_time_s:.3f} s optimal, {escape(summary.versus_manual())}"
                  + (f"; the paper: {paper.cycle_comparison()}" if summary.paper_cycle_s is not None else ""))
    _verification_line(summary.verification, "written trajectories")


def _verification_line(v, what: str) -> None:
    console.print(f"verify: {'passed' if v.passed else '[red]FAILED[/red]'} on {v.trajectories} {what}"
                  + "".join(f"\n  {k}: {', '.join(f)}" for k, f in v.failures.items()))


def verify_table(run) -> None:
    """A VerifyRun: every check of every file, then what disagrees with the summary and what was skipped."""
    t = Table(title="verification")
    for col in ("trajectory", "check", "value", "limit", "ok"):
        t.add_column(col)
    for r in run.files:
        for c in r.report.checks:
            t.add_row(escape(r.label), c.name, f"{c.value:.6g} {c.unit}", f"{c.limit:.6g}",
                      "ok" if c.ok else "fails, as reported" if r.reported_failed else "[red]FAIL[/red]")
        for what in r.skipped:
            t.add_row(escape(r.label), escape(what), "", "", "[red]SKIPPED[/red]")
    console.print(t)
    if run.cell_source:
        console.print(f"cell: {escape(run.cell_source)}", highlight=False, soft_wrap=True)
    for problem in run.problems:
        err_console.print(f"[red]FAIL[/red] {escape(problem)}", highlight=False, soft_wrap=True)
    for what in run.skipped:
        err_console.print(f"[red]not checked[/red]: {escape(what)}", highlight=False, soft_wrap=True)
    ran_ok = run.ran_ok
    reported = [r.label for r in run.files if r.reported_failed and not r.report.ok]
    if reported:
        console.print("baselines compare reports infeasible, failing as reported: " + escape(", ".join(reported)),
                      highlight=False, soft_wrap=True)
    verdict = ("verified, every check passed but those of the baselines reported infeasible" if reported else
               "all checks passed") if run.ok else \
        "every check that ran passed, but not verified: some checks could not run" if ran_ok else "verification FAILED"
    console.print(f"{len(run.files)} trajectories: {verdict}", highlight=False, soft_wrap=True)


def check_table(found) -> None:
    """A CellCheck."""
    t = Table(title=f"{found.cell}: moves")
    arm = found.has_arm
    for col in ("move", "straight [m]", "straight line", "manual [m]", "manual route") + (("arm's start pose",) if arm else ()):
        t.add_column(col)
    for m in found.moves:
        row = [m.move, f"{m.straight_length_m:.4f}",
               "blocked by " + ", ".join(m.straight_blocked_by) if m.straight_blocked_by else "free",
               f"{m.manual_length_m:.4f}",
               "[red]blocked by " + ", ".join(m.manual_blocked_by) + "[/red]" if m.manual_blocked_by else "clear"]
        if arm:
            blocked = m.arm_start_pose_blocked
            row.append(f"[red]{escape(blocked)}[/red]" if blocked else "clear" if m.arm_start_pose_from_home is not False
                       else "clear, in another pose than IK from home's (a link of that one is in a margin)")
        t.add_row(*row)
    console.print(t)
    if found.meshes:
        mt = Table(title=f"{found.cell}: meshes")
        for col in ("shape", "triangles", "bounds [m]", "watertight", "grid nodes", "grid spacing [m]",
                    "grid bound [m]", "grid build [s]"):
            mt.add_column(col)
        for m in found.meshes:
            lo, hi = m.bounds_m
            mt.add_row(m.name, str(m.triangles), f"{[round(v, 3) for v in lo]} to {[round(v, 3) for v in hi]}",
                       "yes" if m.watertight else f"no ({m.open_edges} open edges)",
                       " x ".join(map(str, m.grid_nodes)), f"{m.grid_spacing_m:.4f}", f"{m.grid_bound_m:.4f}",
                       f"{m.grid_build_s:.1f}" + (" (cached)" if m.grid_cached else ""))
        console.print(mt)


def compare_table(run) -> None:
    """A CompareRun: its rows and its CompareSummary."""
    summary = run.summary
    t = Table(title=f"{summary.cell}: optimal against the baselines")
    for col in ("move", "method", "time [s]", "length [m]", "smoothness [deg]", "clearance [m]", "feasible"):
        t.add_column(col)
    for r in run.rows:
        t.add_row(r.move, r.method, f"{r.time_s:.3f}", f"{r.length_m:.4f}", f"{r.smoothness_deg:.3f}",
                  f"{r.min_clearance_m:.4f}", "yes" if r.feasible else "[red]no[/red]")
    console.print(t)
    c = Table(title="cycle")
    theirs = summary.paper is not None
    for col in ("method", "cycle [s]", "every move feasible", "optimal shorter by") + (
            ("the paper's cycle [s]", "the paper's reduction") if theirs else ()):
        c.add_column(col)
    for m in summary.methods:
        red = summary.reduction_pct.get(m)
        ours = (m, f"{summary.cycle_time_s[m]:.3f}", "yes" if summary.all_feasible[m] else "[red]no[/red]",
                f"{red:.2f} %" if red is not None else "-")
        c.add_row(*ours, *((f"{paper.CYCLE_S[m]:.1f}" if m in paper.CYCLE_S else "-",
                            f"{paper.REDUCTION_PCT[m]:.2f} %" if m in paper.REDUCTION_PCT else "-") if theirs else ()))
    console.print(c)
    if summary.optimal_reused_from_cache:
        console.print(f"optimal moves reused from the results cache: {len(summary.optimal_reused_from_cache)}")
    _verification_line(summary.verification, "trajectories")


def simulation_table(run) -> None:
    """A SimulateRun: each move's simulated figures, then its failures (the move, the time, the joint)."""
    t = Table(title="simulation")
    for col in ("move", "item", "tracking max [mm]", "RMS [mm]", "torque [%]", "slosh [deg]", "ok"):
        t.add_column(col)
    for m in run.moves:
        t.add_row(escape(m.move), escape(m.item), f"{1e3 * m.tracking_error_max_m:.3f}",
                  f"{1e3 * m.tracking_error_rms_m:.3f}", f"{m.peak_joint_torque_pct:.1f}", f"{m.slosh_deg:.2f}",
                  "ok" if m.ok else "[red]FAIL[/red]")
    console.print(t)
    for m in run.moves:
        if not m.ok:
            err_console.print(f"[red]FAIL[/red] {escape(m.failure)}", highlight=False, soft_wrap=True)
    if run.table3:
        console.print(f"Table 3 from the simulation: {len(run.table3)} rows in {escape(str(run.directory))}/table3.csv",
                      highlight=False, soft_wrap=True)
    console.print(f"{len(run.moves)} moves simulated: {'passed' if run.ok else 'FAILED'}; "
                  f"{escape(str(run.directory))}/report.md", highlight=False, soft_wrap=True)


def export_table(run) -> None:
    """An ExportRun: each move's file, then what broke a rule, then the read-back's worst difference."""
    t = Table(title=f"export to {run.to} ({run.controller})")
    for col in ("move", "file", "points", "period [ms]", "duration [s]", "taken as", "read back [" + run.to.unit + "]",
                "ok"):
        t.add_column(col)
    for m in run.moves:
        t.add_row(escape(m.move), escape(m.file.name if m.file else "-"), str(m.points), f"{m.period_s * 1e3:g}",
                  f"{m.duration_s:.3f}", escape(m.resampling), f"{m.worst_difference:.3g}",
                  "ok" if m.ok else "[red]FAIL[/red]")
    console.print(t)
    for f in run.failures:
        err_console.print(f"[red]FAIL[/red] {escape(f)}", highlight=False, soft_wrap=True)
    for b in run.sequence_breaks:
        console.print(f"note: {escape(b)}", highlight=False, soft_wrap=True)
    written = [m for m in run.moves if m.file is not None]
    console.print(f"{len(written)} of {len(run.moves)} moves written to {escape(str(run.directory))}"
                  + (f", and {', '.join(escape(f.name) for f in run.extra_files[:1])}" if run.extra_files else "")
                  + f"; read back: worst difference from the plan {run.worst_difference:.3g} {run.to.unit}; "
                  + ("passed" if run.ok else "FAILED"), highlight=False, soft_wrap=True)
