"""A planner's polyline as a B-spline the profiler can time, checked again for collisions.

The spline is the interpolating cubic through the waypoints (chord-length
parameters, not-a-knot ends): it passes through every collision-free waypoint
but may bulge between them. It is sampled every 0.25 mm and checked with the
same signed distances and margins; while it collides, every segment of the
polyline gets a midpoint and the spline is fitted again, which pulls it onto
the polyline.
"""
from dataclasses import dataclass

import numpy as np

from cobotplan.model.cell import Move
from cobotplan.path.bspline import BSpline
from cobotplan.profile.limits import SpeedCaps
from cobotplan.profile.profiler import profile_path
from cobotplan.profile.setpoints import Trajectory, interpolate
from cobotplan.profile.types import ProfilerSettings
from cobotplan.verification.checks import VerifyReport, verify_trajectory

CHECK_STEP_M = 2.5e-4
REFINEMENTS = 6
# wiggly fitted paths have many curvature-critical points
BASELINE_PROFILER = ProfilerSettings(max_nodes=8192, max_critical=4096)


@dataclass
class BaselineRun:
    method: str
    move: str
    feasible: bool
    outcome: str
    trajectory: Trajectory | None
    verification: VerifyReport | None
    waypoints: np.ndarray | None
    planner_iterations: int = 0
    wall_s: float = 0.0


def _dedupe(points: np.ndarray) -> np.ndarray:
    keep = np.concatenate([[True], np.linalg.norm(np.diff(points, axis=0), axis=1) > 1e-9])
    return points[keep]


def _midpoints(points: np.ndarray) -> np.ndarray:
    mids = 0.5 * (points[:-1] + points[1:])
    out = np.empty((2 * points.shape[0] - 1, 3))
    out[0::2], out[1::2] = points, mids
    return out


def collision_free_spline(move: Move, waypoints: np.ndarray, bounds: np.ndarray) -> tuple[BSpline | None, str]:
    pts = _dedupe(np.asarray(waypoints, dtype=float))
    for refinement in range(REFINEMENTS + 1):
        path = BSpline.through(pts, 4)
        dense = path.evaluate(np.linspace(0.0, 1.0, max(int(path.length / CHECK_STEP_M), 100)))
        inside = np.all((dense >= bounds[:, 0] - 1e-12) & (dense <= bounds[:, 1] + 1e-12))
        if inside and move.keepouts.violation(dense) == 0.0:
            return path, f"interpolating cubic through {pts.shape[0]} points ({refinement} refinements)"
        pts = _midpoints(pts)
    return None, f"the fitted spline still collides after {REFINEMENTS} refinements"


def baseline_run(method: str, move: Move, waypoints: np.ndarray | None, bounds: np.ndarray,
                 iterations: int = 0, wall_s: float = 0.0, failure: str = "", caps: SpeedCaps | None = None) -> BaselineRun:
    """Fit, profile with the same profiler (under caps too, where given), interpolate, verify at every setpoint."""
    if waypoints is None:
        return BaselineRun(method, move.name, False, failure or "no path", None, None, None, iterations, wall_s)
    path, note = collision_free_spline(move, waypoints, bounds)
    if path is None:
        return BaselineRun(method, move.name, False, note, None, None, waypoints, iterations, wall_s)
    profile = profile_path(path, move.limits, BASELINE_PROFILER, caps)
    traj = interpolate(path, profile)
    report = verify_trajectory(traj, move.limits, move.keepouts, move.start, move.end)
    if not report.ok and profile.ride is not None:  # the faster verified plan: else the compiled plans'
        compiled = interpolate(path, profile_path(path, move.limits, BASELINE_PROFILER.compiled_only, caps))
        compiled_report = verify_trajectory(compiled, move.limits, move.keepouts, move.start, move.end)
        if compiled_report.ok:
            traj, report = compiled, compiled_report
    outcome = note if report.ok else f"fails verification: {'; '.join(report.failures())}"
    return BaselineRun(method, move.name, report.ok, outcome, traj, report, waypoints, iterations, wall_s)
