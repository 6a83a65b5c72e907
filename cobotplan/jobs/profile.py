"""`cobotplan profile`: one path, profiled, interpolated and checked."""
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cobotplan.errors import InputError
from cobotplan.output.files import read_points
from cobotplan.profile.limits import Limits
from cobotplan.path.bspline import BSpline
from cobotplan.profile.profiler import Profile, profile_path
from cobotplan.profile.setpoints import Trajectory, interpolate
from cobotplan.profile.shapes import ProfileShape, honoured_limits, shaped_trajectory
from cobotplan.verification.checks import VerifyReport, verify_setpoints


MAX_COORDINATE_M = 100.0
MAX_SETPOINTS = 10**7


@dataclass(frozen=True)
class ProfileRun:
    path: BSpline
    profile: Profile | None         # the S-curve profile; None for the other shapes
    trajectory: Trajectory
    verification: VerifyReport
    shape: ProfileShape = ProfileShape.SCURVE


def path_from_csv(csv: Path, through: bool, order: int = 4) -> BSpline:
    pts = read_points(csv)
    field = str(csv)
    if not through and pts.shape[0] < order:
        raise InputError(field, pts.shape[0], f"need at least {order} control points for order {order}")
    if pts.shape[0] < 2:
        raise InputError(field, pts.shape[0], "need at least 2 points")
    far = np.abs(pts) > MAX_COORDINATE_M
    if far.any():
        r, c = np.argwhere(far)[0]
        raise InputError(f"{field} line {r + 2} column {'xyz'[c]}", float(pts[r, c]),
                         f"beyond +-{MAX_COORDINATE_M:g} m: not a robot path in metres")
    gaps = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    if np.any(gaps <= 1e-12):
        k = int(np.argmax(gaps <= 1e-12))
        raise InputError(f"{field} rows {k + 1},{k + 2}", pts[k].tolist(), "consecutive points coincide")
    path = BSpline.through(pts, order) if through else BSpline(pts, order)
    if path.length <= 1e-9:
        raise InputError(field, path.length, "the path has zero length")
    return path


def run_profile(path: BSpline, limits: Limits, shape: ProfileShape = ProfileShape.SCURVE) -> ProfileRun:
    if shape is not ProfileShape.SCURVE:
        traj = shaped_trajectory(path, limits, shape)
        if traj.t.size > MAX_SETPOINTS:
            raise InputError("dt", limits.dt, f"the motion would need {traj.t.size} setpoints")
        report = verify_setpoints(traj.t, traj.xyz, honoured_limits(shape, limits), start=path.start, end=path.end)
        return ProfileRun(path, None, traj, report, shape)
    profile = profile_path(path, limits)
    periods = profile.duration / limits.dt
    if periods > MAX_SETPOINTS:
        raise InputError("dt", limits.dt, f"the {profile.duration:.4g} s motion would need {periods:.3g} setpoints "
                                          f"(at most {MAX_SETPOINTS:.0e})")
    traj = interpolate(path, profile)
    report = verify_setpoints(traj.t, traj.xyz, limits, start=path.start, end=path.end)
    return ProfileRun(path, profile, traj, report)


def summary(run: ProfileRun) -> dict:
    prof, traj = run.profile, run.trajectory
    if prof is None:
        return {
            "shape": run.shape.value, "duration_s": traj.duration, "length_m": run.path.length,
            "peak_v_m_s": float(np.max(np.abs(traj.v))), "peak_a_m_s2": float(np.max(np.abs(traj.a))),
            "peak_j_m_s3": float(np.max(np.abs(traj.j))), "status": "-", "segmentation": "-", "feedrate_error": 0.0,
            "critical_points": [], "segments": [], "verified": run.verification.ok,
            "verification_failures": run.verification.failures(),
            "limits_honoured": [c.name for c in run.verification.checks if c.limit < 1e200],
        }
    return {
        "shape": run.shape.value,
        "duration_s": traj.duration,
        "profile_duration_s": prof.duration,
        "length_m": prof.length,
        "peak_v_m_s": float(np.max(np.abs(traj.v))),
        "peak_a_m_s2": float(np.max(np.abs(traj.a))),
        "peak_j_m_s3": float(np.max(np.abs(traj.j))),
        "status": prof.status.name,
        "segmentation": prof.segmentation.name.lower(),
        "correction_rounds": prof.rounds,
        "feedrate_error": traj.feedrate_error,
        "critical_points": [
            {"u": float(u), "s_m": float(s), "v_lim_m_s": float(v), "binding": b.name.lower()}
            for u, s, v, b in zip(prof.samples.crit_u, prof.samples.crit_s, prof.samples.crit_v,
                                  prof.critical_bindings())
        ],
        "segments": [
            {"s_start_m": g.s_start, "s_end_m": g.s_end, "v_start_m_s": g.v_start, "v_peak_m_s": g.v_peak,
             "v_end_m_s": g.v_end, "duration_s": g.duration, "binding": g.binding}
            for g in prof.segments
        ],
        "verified": run.verification.ok,
        "verification_failures": run.verification.failures(),
        "limits": {"v_max": prof.limits.v_max, "a_max": prof.limits.a_max, "j_max": prof.limits.j_max,
                   "chord_error": prof.limits.chord_error, "dt": prof.limits.dt},
    }
