"""A verified route the arm cannot follow because a joint would move too fast, slowed until it can.

The same path is profiled again under the tool's limits scaled as a uniform time stretch by k
(v_max / k, a_max / k^2, j_max / k^3). A stretch scales every joint speed by 1 / k and every joint
acceleration by 1 / k^2 along the same path, so k follows from the arm's peak ratios. A new profile is
not exactly a stretch of the old one (chord error and the period do not scale), so the result is
verified and followed again, and stretched further while a joint is still over its limit.
A route is slowed whenever a joint speed or acceleration fails, whatever else does: the IK tracker's
steps shrink with a slower motion and can stay on a branch that a fast one jumps off (a manipulability
or tool-axis failure that goes away). Slowing stops once no joint is over its limit, whatever else
fails. The slowed route must still pass every check. The joints take the same path, whatever the
timing (the IK's pull toward home acts per metre, at the pace of the move's speed limit), but not
exactly: the setpoints they are solved at lie closer together.

A route other than the manual one is also slowed only where its joints need it: the joints the arm took along it turn,
every centimetre of path, into the tool speed at which each keeps its limits, its torque's too (joint_caps), a cap the
profiler keeps under along with its own V_lim (profile.limits.SpeedCaps), stretched on top while a
joint is still too fast. The faster of the two ways wins.
"""
import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Callable

import numpy as np

from cobotplan.baselines.fit import baseline_run
from cobotplan.baselines.manual import manual_trajectory
from cobotplan.model.cell import Move
from cobotplan.planning.results import Outcome, Verified
from cobotplan.planning.stages import verify_move
from cobotplan.profile.limits import Limits, SpeedCaps
from cobotplan.profile.profiler import profile_path
from cobotplan.profile.types import ProfilerSettings
from cobotplan.profile.setpoints import Trajectory, interpolate

if TYPE_CHECKING:
    from cobotplan.arm.checks import ArmReport
    from cobotplan.arm.follow import JointMotion
    from cobotplan.arm.model import Arm

MAX_STRETCHES = 4        # re-profiles tried before the route is given up
MAX_STRETCH = 20.0       # a route slower than this many times its profile is given up too (a jump, not a speed)
STRETCH_MARGIN = 1.01    # aim 1 % under the joint limits: a new profile is not an exact stretch
# the joints' speed caps (joint_caps): sampled every CAP_STEP_M of path (at least CAP_MIN_POINTS), CAP_MARGIN
# under the limits; the tool's speed along the path bends the joints too, so a share of each joint's
# acceleration limit is left for it
CAP_STEP_M, CAP_MIN_POINTS = 0.01, 16
CAP_MARGIN = 1.02
CAP_ACCELERATION_SHARE = 0.7
CAP_FLOOR_M_S = 1e-3     # a cap no lower than this: a near-singular pose crawls, it does not stop
# the manual route is timed segment by segment, with a rest at every waypoint: it is only stretched
MANUAL = (Outcome.FALLBACK_MANUAL, Outcome.MANUAL_FASTER)
# a capped result this much faster than the uniform stretch's first try can be is kept without trying it
UNIFORM_SKIP = 0.98
# a capped path has as many critical points as the caps' dips; slowing profiles it once a step, so the
# compiled plans only (the ride plan's programmes would cost a quarter second a step)
CAPPED_PROFILER = ProfilerSettings(max_nodes=8192, max_critical=4096).compiled_only


@dataclass(frozen=True)
class Slowed:
    """A route slowed for the arm: verified at every setpoint, and the arm follows it."""

    found: Verified
    motion: "JointMotion"
    stretch: float           # its time over the route's as found (a uniform stretch: the k of the limits)
    capped: bool = False     # slowed only where the joints need it (joint_caps), not all along


def stretch_needed(report: "ArmReport") -> float:
    """The stretch that brings the peak joint speed, acceleration and torque, and the liquid's slosh, to their
    limits, with the margin (a stretch by k leaves gravity's torque as it is and scales the rest by 1 / k^2:
    arm.dynamics)."""
    torque = report.torque_stretch if math.isfinite(report.torque_stretch) else 1.0
    return max(report.peak_speed_pct / 100.0, math.sqrt(report.peak_acceleration_pct / 100.0), torque,
               report.slosh_stretch, report.zone_stretch, 1.0) * STRETCH_MARGIN


@dataclass(frozen=True)
class Slowing:
    """What slowing a route came to: the slowed route, or None and the last motion the arm failed."""

    slowed: Slowed | None
    last: "JointMotion"      # the arm along the last stretch tried (the unslowed route's when none was)
    stretch: float           # of that last motion


def why_not_followed(motion: "JointMotion", slowing: Slowing | None) -> str:
    """Why the arm cannot follow a route: its first failure as timed, and a link in a margin as timed where
    that is not the first (no slowing clears it), and where slowing it showed what else blocks it, that too."""
    text = str(motion.report.first_failure)
    for blocked in (motion.report.link_failure, motion.report.self_failure):
        if blocked not in (None, motion.report.first_failure):
            text += f", and {blocked}"
    if slowing is not None and slowing.slowed is None and slowing.last is not motion:
        text += f"; slowed x{slowing.stretch:.4f}, {slowing.last.report.first_failure}"
    return text


def try_slowing(move: Move, found: Verified, outcome: Outcome, bounds: np.ndarray, motion: "JointMotion",
                follow: Callable[[Move, Trajectory], "JointMotion"], start_stretch: float = 1.0,
                caps: bool = True) -> Slowing:
    """found, which the arm followed as `motion` and could not, slowed until the arm can (Slowing.slowed; None
    when no joint is too fast and the arm still fails, or MAX_STRETCHES are not enough), with the last
    motion tried; start_stretch: found is already slowed by it. Two ways, the faster wins: a uniform
    stretch, and (unless caps is False, or it is the manual route, timed segment by segment) the joints'
    speed caps along the path (slowed only where they bind)."""
    capped = _capped(move, found, outcome, bounds, motion, follow, start_stretch) if caps and outcome not in MANUAL else None
    # a uniform stretch takes at least its first k times as long (nearly: the chord error does not scale)
    if capped is not None and motion.report.too_fast and \
            capped.found.trajectory.duration <= UNIFORM_SKIP * stretch_needed(motion.report) * found.trajectory.duration:
        return Slowing(capped, capped.motion, capped.stretch)
    uniform = _stretched(move, found, outcome, bounds, motion, follow, start_stretch)
    if capped is not None and (uniform.slowed is None or
                               capped.found.trajectory.duration < uniform.slowed.found.trajectory.duration):
        return replace(uniform, slowed=capped)
    return uniform


def _stretched(move: Move, found: Verified, outcome: Outcome, bounds: np.ndarray, motion: "JointMotion",
               follow: Callable[[Move, Trajectory], "JointMotion"], start_stretch: float) -> Slowing:
    """found slowed as a uniform time stretch, further while a joint is still too fast."""
    if not motion.report.too_fast:
        return Slowing(None, motion, start_stretch)
    return _until_followed(move, found, outcome, bounds, motion, follow, start_stretch * stretch_needed(motion.report),
                           start_stretch, None, None)


def _until_followed(move: Move, found: Verified, outcome: Outcome, bounds: np.ndarray, motion: "JointMotion",
                    follow: Callable[[Move, Trajectory], "JointMotion"], k: float, motion_k: float,
                    caps: SpeedCaps | None, as_found: float | None) -> Slowing:
    """found profiled under the move's limits stretched by k (and caps / k, where given), verified and
    followed, k raised by what the joints still need while one is too fast; motion was followed at
    motion_k. The stretch reported is k, or with caps the time over as_found (the route's unslowed). Where
    only the liquid's slosh was over its limit at the last stretch that failed, the stretch is narrowed
    down between the two (refined_for_slosh): the slosh's k is an estimate from its steady part alone."""
    failed_k, failed = motion_k, motion.report
    for _ in range(MAX_STRETCHES):
        if k > MAX_STRETCH:
            break
        tried = _followed_at(move, found, outcome, bounds, follow, k, caps, as_found)
        if tried is None:
            break
        slowed, motion, motion_k = tried, tried.motion, k
        if slowed.motion.report.ok:
            if _slosh_only(failed):
                slowed = refined_for_slosh(move, found, outcome, bounds, follow, failed_k, k, caps, as_found, slowed)
            return Slowing(slowed, slowed.motion, motion_k)
        if not motion.report.too_fast:
            break
        failed_k, failed = k, motion.report
        k *= stretch_needed(motion.report)
    return Slowing(None, motion, motion_k)


# the stretch between the last that failed on the slosh alone and the first that passed: narrowed this many times
SLOSH_REFINEMENTS = 3


def _slosh_only(report: "ArmReport") -> bool:
    from cobotplan.arm.checks import SLOSH_CHECK

    return {c.name for c in report.checks if not c.ok} == {SLOSH_CHECK}


def refined_for_slosh(move: Move, found: Verified, outcome: Outcome, bounds: np.ndarray,
                      follow: Callable[[Move, Trajectory], "JointMotion"], low: float, high: float,
                      caps: SpeedCaps | None, as_found: float | None, passed: Slowed) -> Slowed:
    """The fastest of SLOSH_REFINEMENTS stretches between low (the slosh over its limit) and high (passed,
    as `passed`), halving the gap each time (geometrically), that passes every check."""
    best = passed
    for _ in range(SLOSH_REFINEMENTS):
        mid = math.sqrt(low * high)
        tried = _followed_at(move, found, outcome, bounds, follow, mid, caps, as_found)
        if tried is not None and tried.motion.report.ok:
            best, high = tried, mid
        else:
            low = mid
    return best


def _followed_at(move: Move, found: Verified, outcome: Outcome, bounds: np.ndarray,
                 follow: Callable[[Move, Trajectory], "JointMotion"], k: float, caps: SpeedCaps | None,
                 as_found: float | None) -> Slowed | None:
    """found timed at stretch k (caps / k), verified against the move's own limits and followed by the arm:
    the result whether or not the arm passes (None: it did not profile or verify)."""
    traj = _profiled(move, found, outcome, move.limits.stretched(k), bounds, None if caps is None else caps.scaled(1.0 / k))
    if traj is None:
        return None
    report = verify_move(move, traj)  # against the move's own limits: a slower motion must still pass
    if not report.ok:
        return None
    motion = follow(move, traj)
    stretch = k if caps is None else traj.duration / as_found
    return Slowed(Verified(traj, found.control_points, report, found.knots), motion, stretch, capped=caps is not None)


def joint_bound_speed(rate: np.ndarray, bend: np.ndarray, speed_limit: np.ndarray,
                      acceleration_limit: np.ndarray) -> np.ndarray:
    """Per sample, the tool speed [m/s] at which every joint keeps its speed limit and CAP_ACCELERATION_SHARE
    of its acceleration limit, from each joint's |dq/ds| (rate, rad/m) and |d2q/ds2| (bend, rad/m^2)."""
    with np.errstate(divide="ignore"):
        speed = np.min(speed_limit / rate, axis=1)
        accel = np.min(np.sqrt(CAP_ACCELERATION_SHARE * acceleration_limit / bend), axis=1)
    return np.minimum(speed, accel)


def torque_bound_speed(arm: "Arm", item, q: np.ndarray, rate: np.ndarray, bend: np.ndarray,
                       a_max: float) -> np.ndarray:
    """Per sample, the tool speed [m/s] at which every joint keeps its torque limit, from the joints q, their
    dq/ds (rate, rad/m) and d2q/ds2 (bend, rad/m^2) with item in the tool. Along a path the torque is
    tau = M q' s'' + (M q'' + C(q, q') q') s'^2 + g (q' per metre of path), and |s''| <= a_max: so
    s'^2 <= (limit - |g| - |M q'| a_max) / |M q'' + C q'|. Inf where that room is gone (the tool's own
    acceleration needs it: a uniform stretch, which lowers a_max too, is what helps there)."""
    from cobotplan.arm.dynamics import holding_torques, inverse_dynamics

    zero = np.zeros_like(q)
    g = holding_torques(arm, item, q)
    along = inverse_dynamics(arm, item, q, zero, rate) - g        # M q'
    bending = inverse_dynamics(arm, item, q, rate, bend) - g      # M q'' + C(q, q') q'
    room = arm.torque_limit / CAP_MARGIN - np.abs(g) - np.abs(along) * a_max
    with np.errstate(divide="ignore", invalid="ignore"):
        speed = np.where(room > 0, np.sqrt(np.maximum(room, 0.0) / np.abs(bending)), np.inf)
    return np.min(speed, axis=1)


def joint_caps(arm: "Arm", traj: Trajectory, joints: np.ndarray, limits: Limits, item=None,
               shapes: tuple = ()) -> SpeedCaps | None:
    """The tool speeds along traj's path [m/s] at which every joint keeps its limits, from the joints the
    arm took along it (a time stretch leaves them where they are: the IK pulls per metre): each joint's speed
    limit over its rate per metre of path, and the root of CAP_ACCELERATION_SHARE of its acceleration
    limit over its curvature per metre squared (the rest is left for the tool's own acceleration along
    the path), and the speed at which its torque keeps its limit with item in the tool (torque_bound_speed),
    with CAP_MARGIN to spare; on a grid every CAP_STEP_M, each value the lowest of its neighbours', so that
    the line between two grid points stays under both; and the coworker's zones' caps on the tool's speed, where
    shapes have a ruled safety area (safety.zones). None: no cap is under v_max."""
    keep = np.concatenate([[True], np.diff(traj.s) > 0])
    s, u, q = traj.s[keep], traj.u[keep], joints[keep]
    if s.size < 2 or s[-1] <= 0:
        return None
    grid = np.linspace(0.0, s[-1], max(CAP_MIN_POINTS, int(np.ceil(s[-1] / CAP_STEP_M)) + 1))
    qg = np.column_stack([np.interp(grid, s, q[:, j]) for j in range(q.shape[1])])
    rate = np.gradient(qg, grid, axis=0)
    bend = np.gradient(rate, grid, axis=0)
    cap = joint_bound_speed(np.abs(rate), np.abs(bend), arm.speed_limit, arm.acceleration_limit) / CAP_MARGIN
    cap = np.minimum(cap, torque_bound_speed(arm, item, qg, rate, bend, limits.a_max))
    cap = np.minimum(cap, _zone_caps(arm, item, traj, keep, grid, qg, shapes, limits.v_max))
    cap = np.minimum.reduce([cap, np.r_[cap[0], cap[:-1]], np.r_[cap[1:], cap[-1]]])
    if not np.any(cap < limits.v_max):
        return None
    ug = np.interp(grid, s, u)
    ug[0], ug[-1] = u[0], u[-1]
    return SpeedCaps(ug, np.clip(cap, CAP_FLOOR_M_S, None)) if np.all(np.diff(ug) > 0) else None


def _zone_caps(arm: "Arm", item, traj: Trajectory, keep: np.ndarray, grid: np.ndarray, qg: np.ndarray,
               shapes: tuple, v_max: float) -> np.ndarray:
    """The zones' tool speed caps at the grid's path lengths, CAP_MARGIN under them (inf: no zone): the tool
    point's own, and where a link comes nearer an area than the tool, the tool speed at which the link's nearest
    point keeps its cap (that point's travel per metre of path, from the joints qg on the grid)."""
    from cobotplan.arm.zone_links import link_zone_steps
    from cobotplan.safety.zones import robot_mass_kg, zone_speeds

    s, xyz = traj.s[keep], traj.xyz[keep]
    points = np.column_stack([np.interp(grid, s, xyz[:, k]) for k in range(3)])
    mass = robot_mass_kg(arm, item)
    zones = zone_speeds(tuple(shapes), points, mass)
    if zones is None:
        return np.full(len(grid), np.inf)
    cap = zones.cap_m_s.copy()
    links = link_zone_steps(arm, qg, points, tuple(shapes), mass, v_max / np.diff(grid))
    with np.errstate(divide="ignore", invalid="ignore"):
        per_metre = links.displacement_m / np.diff(grid)
        step_cap = np.where(per_metre > 0, links.cap_m_s / per_metre, np.inf)
    cap[:-1] = np.minimum(cap[:-1], step_cap)
    cap[1:] = np.minimum(cap[1:], step_cap)
    return cap / CAP_MARGIN


def _capped(move: Move, found: Verified, outcome: Outcome, bounds: np.ndarray, motion: "JointMotion",
            follow: Callable[[Move, Trajectory], "JointMotion"], start_stretch: float) -> Slowed | None:
    """found profiled under the move's limits and the joints' speed caps (joint_caps), stretched uniformly
    on top while a joint is still too fast; None where that fails a check or needs MAX_STRETCHES."""
    caps = joint_caps(move.arm, found.trajectory, motion.joints, move.limits, move.item,
                      move.keepouts.shapes) if motion.report.too_fast else None
    if caps is None:
        return None
    as_found = found.trajectory.duration / start_stretch   # the route's own time, unslowed
    return _until_followed(move, found, outcome, bounds, motion, follow, 1.0, start_stretch, caps, as_found).slowed


def _profiled(move: Move, found: Verified, outcome: Outcome, limits: Limits, bounds: np.ndarray,
              caps: SpeedCaps | None = None) -> Trajectory | None:
    """found's path timed under limits: a B-spline by the profiler, the manual route segment by segment,
    a polyline as the baselines time it."""
    if outcome in MANUAL:                   # a rest at every waypoint
        return manual_trajectory(move.route, limits)
    if found.knots is None:                 # a polyline route: the interpolating cubic through it
        run = baseline_run(outcome.value, replace(move, limits=limits), found.control_points, bounds, caps=caps)
        return run.trajectory if run.feasible else None
    path = found.spline()
    if caps is None:
        return interpolate(path, profile_path(path, limits, ProfilerSettings().compiled_only))
    profile = profile_path(path, limits, CAPPED_PROFILER, caps)
    return interpolate(path, profile) if profile.status.trusted else None
