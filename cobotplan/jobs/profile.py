"""`cobotplan profile`: one path, profiled, interpolated and checked."""
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cobotplan.config.types import MAX_COORDINATE_M
from cobotplan.errors import InputError
from cobotplan.output.files import read_points
from cobotplan.profile.limits import Limits
from cobotplan.path.bspline import BSpline
from cobotplan.profile.profiler import Profile, profile_any_path
from cobotplan.profile.setpoints import TooManySetpoints, Trajectory, interpolate
from cobotplan.profile.stops import timed_with_stops
from cobotplan.profile.shapes import ProfileShape, honoured_limits, shaped_trajectory
from cobotplan.verification.checks import VerifyReport, verify_trajectory




@dataclass(frozen=True)
class ProfileRun:
    path: BSpline
    profiles: tuple[Profile, ...]   # the S-curve profile of each piece between cusps; () for the other shapes
    trajectory: Trajectory
    verification: VerifyReport
    shape: ProfileShape = ProfileShape.SCURVE
    stops_s: tuple[float, ...] = ()  # arc lengths [m] of the cusps where the motion stops

    @property
    def profile(self) -> Profile | None:
        """The profile when the path has no cusp (one piece)."""
        return self.profiles[0] if len(self.profiles) == 1 else None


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
    """The path timed with the shape, stopping at its cusps, and its setpoints verified."""
    profiles: list[Profile] = []

    def time_piece(piece: BSpline) -> Trajectory:
        if shape is not ProfileShape.SCURVE:
            return shaped_trajectory(piece, limits, shape)
        profiles.append(profile_any_path(piece, limits))
        return interpolate(piece, profiles[-1])

    try:
        traj, found = timed_with_stops(path, time_piece)
    except TooManySetpoints as exc:
        raise InputError("dt", limits.dt, f"{exc}: raise v_max or dt") from None
    honoured = honoured_limits(shape, limits)
    report = verify_trajectory(traj, honoured, start=path.start, end=path.end)
    stops_s = tuple(float(s) for s in path.arc_length(found.u)) if found.u.size else ()
    return ProfileRun(path, tuple(profiles), traj, report, shape, stops_s)


def arm_for(cell_yaml: Path):
    """The cell `profile --arm` takes its arm from (its obstacles and safety areas are the links' keep-outs)."""
    from cobotplan.model.cell import load_cell

    cell = load_cell(cell_yaml)
    if cell.arm is None:
        raise InputError("--arm", str(cell_yaml), "the cell has no robot.arm")
    return cell


def follow_arm(cell, traj: Trajectory, pace_m_s: float):
    """IK and every joint-space check at every setpoint (links against every obstacle and safety area),
    from the start point's pose, else from the first of the other start poses the arm follows it from,
    else through the first pose along the path it follows it through (planning.start_poses: the elbow
    may pass the other side of a shape; a profile is never slowed); failing, the first motion. pace_m_s:
    the speed limit the profile kept (Arm.track)."""
    from cobotplan.arm.checks import follow, other_start_poses
    from cobotplan.arm.via import via_poses
    from cobotplan.planning.start_poses import OTHER_START_POSES, VIA_FOLLOWED

    shapes = cell.obstacles + cell.safety_areas

    def poses():   # (start pose, pose the IK pulls toward); lazy: the poses along are screened only if needed
        for pose in other_start_poses(cell.arm, traj.xyz[0], shapes)[:OTHER_START_POSES]:
            yield pose.joints, pose.joints
        for via in via_poses(cell.arm, traj.xyz, traj.s, shapes, pace_m_s)[:VIA_FOLLOWED]:
            yield via.start, via.via

    motion = follow(cell.arm, traj.t, traj.xyz, shapes, pace_m_s)
    if not motion.report.ok:
        for start, rest in poses():
            other = follow(cell.arm, traj.t, traj.xyz, shapes, pace_m_s, q_start=start, rest=rest)
            if other.report.ok:
                return other
    return motion


def summary(run: ProfileRun) -> dict:
    traj = run.trajectory
    if not run.profiles:
        return {
            "shape": run.shape.value, "duration_s": traj.duration, "length_m": run.path.length,
            "peak_v_m_s": float(np.max(np.abs(traj.v))), "peak_a_m_s2": float(np.max(np.abs(traj.a))),
            "peak_j_m_s3": float(np.max(np.abs(traj.j))), "status": "-", "segmentation": "-", "feedrate_error": 0.0,
            "critical_points": [], "segments": [], "stops_s_m": list(run.stops_s), "verified": run.verification.ok,
            "verification_failures": run.verification.failures(),
            "limits_honoured": [c.name for c in run.verification.checks if c.limit < 1e200],
        }
    offsets = np.concatenate([[0.0], np.cumsum([p.length for p in run.profiles])])
    prof = run.profiles[0]
    return {
        "shape": run.shape.value,
        "duration_s": traj.duration,
        "profile_duration_s": float(sum(p.duration for p in run.profiles)),
        "length_m": float(offsets[-1]),
        "peak_v_m_s": float(np.max(np.abs(traj.v))),
        "peak_a_m_s2": float(np.max(np.abs(traj.a))),
        "peak_j_m_s3": float(np.max(np.abs(traj.j))),
        "status": max((p.status for p in run.profiles), key=lambda st: st.value).name,
        "segmentation": prof.segmentation.name.lower(),
        "correction_rounds": max(p.rounds for p in run.profiles),
        "feedrate_error": traj.feedrate_error,
        "stops_s_m": list(run.stops_s),
        "critical_points": [
            {"s_m": float(s + off), "v_lim_m_s": float(v), "binding": b.name.lower()}
            for p, off in zip(run.profiles, offsets)
            for s, v, b in zip(p.samples.crit_s, p.samples.crit_v, p.critical_bindings())
        ],
        "segments": [
            {"s_start_m": g.s_start + off, "s_end_m": g.s_end + off, "v_start_m_s": g.v_start,
             "v_peak_m_s": g.v_peak, "v_end_m_s": g.v_end, "duration_s": g.duration, "binding": g.binding}
            for p, off in zip(run.profiles, offsets) for g in p.segments
        ],
        "verified": run.verification.ok,
        "verification_failures": run.verification.failures(),
        "limits": {"v_max": prof.limits.v_max, "a_max": prof.limits.a_max, "j_max": prof.limits.j_max,
                   "chord_error": prof.limits.chord_error, "dt": prof.limits.dt},
    }
