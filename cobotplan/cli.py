"""The command line: thin typer commands. Errors are caught and printed here.

Exit codes: 0 success; 1 a result failed its checks (infeasible move or failed
verification); 2 bad input.
"""
import json
import sys
from pathlib import Path
from typing import Optional

import typer

from cobotplan.errors import InputError

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  help="Minimum-time, jerk-limited, collision-free paths for collaborative robot cells (SI units).")

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


@app.callback()
def _root(version: bool = typer.Option(False, "--version", help="Print the version and exit.")):
    if version:
        from cobotplan import __version__

        typer.echo(__version__)
        raise typer.Exit()


def _fail_input(exc: InputError) -> None:
    from cobotplan.render import err_console

    err_console.print(f"error: {exc}", markup=False, highlight=False, soft_wrap=True)
    raise typer.Exit(EXIT_BAD_INPUT)


def _limits(limits_file: Optional[Path], **flags):
    from cobotplan.config.limits import LimitsConfig
    from cobotplan.config.loading import load_yaml, validate

    base = validate(LimitsConfig, load_yaml(limits_file), str(limits_file)) if limits_file else LimitsConfig()
    merged = base.model_dump() | {k: v for k, v in flags.items() if v is not None}
    return validate(LimitsConfig, merged, "limits").to_limits()


@app.command()
def profile(
    path_csv: Path = typer.Argument(..., help="CSV with columns x,y,z [m]: B-spline control points."),
    through: bool = typer.Option(False, "--through", help="The rows are waypoints an interpolating cubic passes through."),
    limits_file: Optional[Path] = typer.Option(None, "--limits", help="YAML with v_max, a_max, j_max, chord_error, dt."),
    v_max: Optional[float] = typer.Option(None, help="speed limit [m/s] (default 0.1)"),
    a_max: Optional[float] = typer.Option(None, help="acceleration limit [m/s^2] (default 0.1)"),
    j_max: Optional[float] = typer.Option(None, help="jerk limit [m/s^3] (default 0.15)"),
    chord_error: Optional[float] = typer.Option(None, help="chord error per period [m] (default 2.5e-6)"),
    dt: Optional[float] = typer.Option(None, help="interpolation period [s] (default 0.001)"),
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="Write setpoints t,x,y,z,s,v,a,j (SI) here."),
    as_json: bool = typer.Option(False, "--json", help="Print the summary as JSON."),
    plot: Optional[Path] = typer.Option(None, "--plot", help="PNG of v, a, j against t and v(s) against V_lim(s)."),
):
    """Profile one path: the fastest jerk-limited motion along it."""
    try:
        from cobotplan.io import table_csv, write_atomic
        from cobotplan.profile.setpoints import COLUMNS
        from cobotplan.profile_job import path_from_csv, run_profile, summary

        limits = _limits(limits_file, v_max=v_max, a_max=a_max, j_max=j_max, chord_error=chord_error, dt=dt)
        run = run_profile(path_from_csv(path_csv, through), limits)
    except InputError as exc:
        _fail_input(exc)
    data = summary(run)
    if output:
        write_atomic(output, table_csv(COLUMNS, run.trajectory.table()))
    if plot:
        from cobotplan.plots import plot_kinematics

        plot_kinematics({"s-curve": run.trajectory}, plot, profile=run.profile)
    if as_json:
        typer.echo(json.dumps(data, indent=2))
    else:
        from cobotplan.render import profile_summary

        profile_summary(data)
    raise typer.Exit(EXIT_OK if run.verification.ok else EXIT_FAILED)


def main() -> None:
    try:
        app()
    except KeyboardInterrupt:
        sys.exit(130)
