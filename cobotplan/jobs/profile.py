"""`cobotplan profile`: one path, profiled, interpolated and checked."""
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from cobotplan.config.types import MAX_COORDINATE_M
from cobotplan.errors import InputError
from cobotplan.geometry.shapes import KeepOuts
from cobotplan.output.files import read_points
from cobotplan.output.summary import CriticalPointSummary, ProfileSummary, SegmentSummary
from cobotplan.profile.limits import Limits, unbounded
from cobotplan.path.bspline import BSpline
from cobotplan.profile.profiler import Profile, profile_any_path
from cobotplan.profile.setpoints import TooManySetpoints, Trajectory, interpolate
from cobotplan.profile.stops import timed_with_stops
from cobotplan.profile.shapes import ProfileShape, honoured_limits, shaped_trajectory
from cobotplan.verification.checks import VerifyReport, verify_trajectory

if TYPE_CHECKING:
    from cobotplan.arm.follow import JointMotion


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


# A path a profile takes: at most this many points (a spline's basis grows with them: a million-row CSV
# asked for 1.9 GiB), none closer than this to the next (points a few 1e-11 m apart bend the spline
# through them into loops the profiler crawls round for minutes: no robot resolves a micrometre)
MAX_PATH_POINTS = 20_000
MIN_POINT_GAP_M = 1e-6


def path_from_csv(csv: Path, through: bool, order: int = 4) -> BSpline:
    pts = read_points(csv, max_rows=MAX_PATH_POINTS)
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
    if np.any(gaps < MIN_POINT_GAP_M):
        k = int(np.argmax(gaps < MIN_POINT_GAP_M))
        raise InputError(f"{field} rows {k + 1},{k + 2}", pts[k].tolist(),
                         f"consecutive points coincide (closer than {MIN_POINT_GAP_M:g} m)")
    path = BSpline.through(pts, order) if through else BSpline(pts, order)
    if path.length <= 1e-9:
        raise InputError(field, path.length, "the path has zero length")
    return path


def run_profile(path: BSpline, limits: Limits, shape: ProfileShape = ProfileShape.SCURVE,
                keepouts: KeepOuts | None = None, bounds: np.ndarray | None = None) -> ProfileRun:
    """The path timed with the shape, stopping at its cusps, and its setpoints verified (clear of keepouts
    and inside bounds, where given: a cell's, with --arm)."""
    honoured = honoured_limits(shape, limits)

    def timed(ride: bool):
        profiles: list[Profile] = []

        def time_piece(piece: BSpline) -> Trajectory:
            if shape is not ProfileShape.SCURVE:
                return shaped_trajectory(piece, limits, shape)
            profiles.append(profile_any_path(piece, limits, ride=ride))
            return interpolate(piece, profiles[-1])

        try:
            traj, found = timed_with_stops(path, time_piece)
        except TooManySetpoints as exc:
            raise InputError("dt", limits.dt, f"{exc}: raise v_max or dt") from None
        report = verify_trajectory(traj, honoured, keepouts, start=path.start, end=path.end, bounds=bounds)
        return profiles, traj, found, report

    profiles, traj, found, report = timed(ride=True)
    if not report.ok and any(p.ride is not None for p in profiles):
        # the faster verified plan: where the ride plan's setpoints fail a check, the compiled plans'
        compiled = timed(ride=False)
        if compiled[3].ok:
            profiles, traj, found, report = compiled
    stops_s = tuple(float(s) for s in path.arc_length(found.breaks)) if found.breaks.size else ()
    return ProfileRun(path, tuple(profiles), traj, report, shape, stops_s)


def arm_for(cell_yaml: Path):
    """The cell `profile --arm` takes its arm from (its obstacles and safety areas are the links' keep-outs)."""
    from cobotplan.model.cell import load_cell

    cell = load_cell(cell_yaml)
    if cell.arm is None:
        raise InputError("--arm", str(cell_yaml), "the cell has no robot.arm")
    return cell


def out_of_reach(arm, traj: Trajectory) -> float:
    """How far the trajectory's path leaves the arm's reach, tool pointing down (0: it does not) [m]: IK
    tracked along it every centimetre (arm.reach.route_reach)."""
    from cobotplan.arm.reach import ROUTE_SAMPLE_M, route_reach

    marks = np.searchsorted(traj.s, np.arange(0.0, float(traj.s[-1]), ROUTE_SAMPLE_M))
    return route_reach(arm, traj.xyz[np.unique(np.append(marks, len(traj.s) - 1))])


def follow_arm(cell, traj: Trajectory, limits: Limits, item=None):
    """IK and every joint-space check at every setpoint (links against every obstacle and safety area),
    through planning.arm.follow_route as the optimiser's routes are: from the start point's pose, else
    from the first other start pose, or pose along the path, the arm follows it from (the elbow may pass
    the other side of a shape). A profile is never slowed. Failing, the motion from the start pose. The
    torques are checked with item (payload.items.Item; None: nothing) in the tool."""
    from cobotplan.geometry.shapes import KeepOuts
    from cobotplan.model.cell import Move
    from cobotplan.planning.arm.follow import follow_route
    from cobotplan.planning.arm.start_poses import OTHER_START_POSES
    from cobotplan.planning.results import Outcome, Verified

    move = Move(name="path", sequence="path", start=traj.xyz[0], end=traj.xyz[-1], waypoints=np.zeros((0, 3)),
                limits=limits, keepouts=KeepOuts(cell.obstacles + cell.safety_areas), safety_area=None, arm=cell.arm,
                item=item)
    route = Verified(traj, np.vstack([move.start, move.end]), None)
    return follow_route(move, route, Outcome.VERIFIED, cell.bounds, other_poses=OTHER_START_POSES, slow=False).motion


def summary(run: ProfileRun) -> ProfileSummary:
    traj = run.trajectory
    peaks = {"peak_v_m_s": float(np.max(np.abs(traj.v))), "peak_a_m_s2": float(np.max(np.abs(traj.a))),
             "peak_j_m_s3": float(np.max(np.abs(traj.j)))}
    verdict = {"verified": run.verification.ok, "verification_failures": run.verification.failures()}
    if not run.profiles:
        return ProfileSummary(shape=run.shape.value, duration_s=traj.duration, length_m=run.path.length, **peaks,
                              status="-", segmentation="-", feedrate_error=0.0, critical_points=[], segments=[],
                              stops_s_m=list(run.stops_s), **verdict,
                              limits_honoured=[c.name for c in run.verification.checks if not unbounded(c.limit)])
    offsets = np.concatenate([[0.0], np.cumsum([p.length for p in run.profiles])])
    prof = run.profiles[0]
    return ProfileSummary(
        shape=run.shape.value, duration_s=traj.duration,
        profile_duration_s=float(sum(p.duration for p in run.profiles)), length_m=float(offsets[-1]), **peaks,
        status=max((p.status for p in run.profiles), key=lambda st: st.value).name,
        segmentation=prof.segmentation.name.lower(),
        correction_rounds=max(p.rounds for p in run.profiles),
        feedrate_error=traj.feedrate_error,
        stops_s_m=list(run.stops_s),
        critical_points=[CriticalPointSummary(s_m=float(s + off), v_lim_m_s=float(v), binding=b.name.lower())
                         for p, off in zip(run.profiles, offsets)
                         for s, v, b in zip(p.samples.crit_s, p.samples.crit_v, p.critical_bindings())],
        segments=[SegmentSummary(s_start_m=g.s_start + off, s_end_m=g.s_end + off, v_start_m_s=g.v_start,
                                 v_peak_m_s=g.v_peak, v_end_m_s=g.v_end, duration_s=g.duration,
                                 binding=g.binding.label)
                  for p, off in zip(run.profiles, offsets) for g in p.segments],
        **verdict,
        limits={"v_max": prof.limits.v_max, "a_max": prof.limits.a_max, "j_max": prof.limits.j_max,
                "chord_error": prof.limits.chord_error, "dt": prof.limits.dt})


@dataclass(frozen=True, kw_only=True)
class ProfileRequest:
    """`cobotplan profile`, as parsed: plain checked data."""

    path_csv: Path
    through: bool
    limits: Limits
    shape: ProfileShape
    output: Path | None = None       # setpoints t,x,y,z,s,v,a,j
    plot: Path | None = None         # PNG of the kinematics
    arm_cell: Path | None = None     # a cell whose robot.arm must follow the trajectory
    limits_file: Path | None = None  # an input of the run: never overwritten
    item: str | None = None          # what the tool carries along it: a name of the arm cell's items or a built-in

    @property
    def inputs(self) -> tuple[Path, ...]:
        return tuple(p for p in (self.path_csv, self.limits_file, self.arm_cell) if p is not None)

    @property
    def joints_output(self) -> Path | None:
        """<output>.joints.csv beside the setpoints, with an arm."""
        return self.output.with_name(self.output.stem + ".joints.csv") if self.output and self.arm_cell else None


@dataclass(frozen=True)
class ProfileResult:
    run: ProfileRun
    summary: ProfileSummary
    motion: "JointMotion | None"     # the arm along the trajectory (None: no --arm)

    @property
    def ok(self) -> bool:
        return self.run.verification.ok and (self.motion is None or self.motion.report.ok)


def profile_job(request: ProfileRequest) -> ProfileResult:
    """The path profiled, checked (with an arm, followed and checked in joint space), then written: a
    trajectory that fails a check is never written (InputError, exit 2)."""
    from cobotplan.payload.items import carried
    from cobotplan.output.files import check_output, table_csv, write_atomic
    from cobotplan.output.report import arm_figures, write_joints_table
    from cobotplan.output.results_dir import check_outputs
    from cobotplan.profile.setpoints import COLUMNS

    outputs = {"-o": request.output, "--plot": request.plot, "-o's joints file": request.joints_output}
    for target in outputs.values():
        if target is not None:
            check_output(target, request.inputs)
    check_outputs(outputs)
    cell = arm_for(request.arm_cell) if request.arm_cell else None
    if request.item is not None and cell is None:
        raise InputError("--item", request.item, "needs --arm: the item's torques are the arm's")
    item = carried(cell.items, request.item, "--item") if cell is not None else None
    run = run_profile(path_from_csv(request.path_csv, request.through), request.limits, request.shape,
                      *((cell.tool_keepouts, cell.bounds) if cell is not None else ()))
    if cell is not None:   # out of reach, the IK would jump and a joint's speed take the blame
        out_by = out_of_reach(cell.arm, run.trajectory)
        if out_by > 0.0:
            raise InputError("--arm", str(request.arm_cell), f"the path leaves the arm's reach, tool pointing down, "
                                                             f"by up to {out_by:.4g} m: nothing written")
    if request.output and not run.verification.ok:
        raise InputError("-o", str(request.output), "the trajectory does not pass its checks "
                                                    f"({'; '.join(run.verification.failures())}): nothing written")
    motion = follow_arm(cell, run.trajectory, request.limits, item) if cell else None
    if motion is not None and request.output and not motion.report.ok:
        raise InputError("--arm", str(request.arm_cell), f"the arm cannot follow the trajectory "
                                                          f"({motion.report.first_failure}): nothing written")
    if request.output:
        write_atomic(request.output, table_csv(COLUMNS, run.trajectory.table()), request.inputs)
        if motion is not None:
            write_joints_table(request.joints_output, run.trajectory.t, motion.joints, cell.arm.joint_names,
                               request.inputs)
    if request.plot:
        from cobotplan.output.figures import plot_kinematics

        plot_kinematics({request.shape.value: run.trajectory}, request.plot, profile=run.profile)
    found = summary(run)
    if motion is not None:
        found = replace(found, arm=arm_figures(motion.report))
    return ProfileResult(run, found, motion)
