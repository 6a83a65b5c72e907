"""A verified route the arm cannot follow because a joint would move too fast, slowed until it can.

The same path is profiled again under the tool's limits scaled as a uniform time stretch by k
(v_max / k, a_max / k^2, j_max / k^3). A stretch scales every joint speed by 1 / k and every joint
acceleration by 1 / k^2 along the same path, so k follows from the arm's peak ratios. A new profile is
not exactly a stretch of the old one (chord error and the period do not scale), so the result is
verified and followed again, and stretched further while a joint is still over its limit.
A route is slowed whenever a joint speed or acceleration fails, whatever else does: the IK tracker's
steps shrink with a slower motion and can stay on a branch that a fast one jumps off (a manipulability
or tool-axis failure that goes away). Slowing stops once no joint is over its limit, whatever else
fails. The slowed route must still pass every check: the joints along the same path change little
with time, but they do change (the IK's pull toward home runs at the pace of the tool's peak speed, so
a slower motion pulls further per metre and moves the links a little), and a link that cleared a shape
at speed can touch its margin when slowed.
"""
import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Callable

import numpy as np

from cobotplan.baselines.fit import baseline_run
from cobotplan.baselines.manual import manual_trajectory
from cobotplan.model.cell import Move
from cobotplan.path.bspline import BSpline
from cobotplan.planning.stages import Outcome, Verified, verify_move
from cobotplan.profile.limits import Limits
from cobotplan.profile.profiler import profile_path
from cobotplan.profile.setpoints import Trajectory, interpolate

if TYPE_CHECKING:
    from cobotplan.arm.checks import ArmReport, JointMotion

MAX_STRETCHES = 4        # re-profiles tried before the route is given up
MAX_STRETCH = 20.0       # a route slower than this many times its profile is given up too (a jump, not a speed)
STRETCH_MARGIN = 1.01    # aim 1 % under the joint limits: a new profile is not an exact stretch


@dataclass(frozen=True)
class Slowed:
    """A route slowed for the arm: verified at every setpoint, and the arm follows it."""

    found: Verified
    motion: "JointMotion"
    stretch: float           # k: the tool's limits were v_max / k, a_max / k^2, j_max / k^3


def too_fast(report: "ArmReport") -> bool:
    """A joint goes over its speed or acceleration limit: a slower motion along the same path may not."""
    from cobotplan.arm.checks import JOINT_ACCELERATION_CHECK, JOINT_SPEED_CHECK

    return any(not c.ok and c.name in (JOINT_SPEED_CHECK, JOINT_ACCELERATION_CHECK) for c in report.checks)


def stretch_needed(report: "ArmReport") -> float:
    """The stretch that brings the peak joint speed and acceleration to their limits, with the margin."""
    return max(report.peak_speed_pct / 100.0, math.sqrt(report.peak_acceleration_pct / 100.0), 1.0) * STRETCH_MARGIN


@dataclass(frozen=True)
class Slowing:
    """What slowing a route came to: the slowed route, or None and the last motion the arm failed."""

    slowed: Slowed | None
    last: "JointMotion"      # the arm along the last stretch tried (the unslowed route's when none was)
    stretch: float           # of that last motion


def why_not_followed(motion: "JointMotion", slowing: Slowing) -> str:
    """Why the arm cannot follow a route: its first failure as timed, and where slowing it showed what
    else blocks it (a link the slower motion moves into a margin), that too."""
    text = str(motion.report.first_failure)
    if slowing.slowed is None and slowing.last is not motion:
        text += f"; slowed x{slowing.stretch:.4f}, {slowing.last.report.first_failure}"
    return text


def try_slowing(move: Move, found: Verified, outcome: Outcome, bounds: np.ndarray, motion: "JointMotion",
                follow: Callable[[Move, Trajectory], "JointMotion"], start_stretch: float = 1.0) -> Slowing:
    """found, which the arm followed as `motion` and could not, slowed until the arm can (Slowing.slowed; None
    when no joint is too fast and the arm still fails, or MAX_STRETCHES are not enough), with the last
    motion tried; start_stretch: found is already slowed by it."""
    k = start_stretch
    for _ in range(MAX_STRETCHES):
        following = k * stretch_needed(motion.report)
        if not too_fast(motion.report) or following > MAX_STRETCH:
            break
        traj = _profiled(move, found, outcome, move.limits.stretched(following), bounds)
        if traj is None:
            break
        report = verify_move(move, traj)  # against the move's own limits: a slower motion must still pass
        if not report.ok:
            break
        k = following
        motion = follow(move, traj)
        if motion.report.ok:
            return Slowing(Slowed(Verified(traj, found.control_points, report, found.knots), motion, k), motion, k)
    return Slowing(None, motion, k)


def _profiled(move: Move, found: Verified, outcome: Outcome, limits: Limits, bounds: np.ndarray) -> Trajectory | None:
    """found's path timed under limits: a B-spline by the profiler, the manual route segment by segment,
    a polyline as the baselines time it."""
    if outcome in (Outcome.FALLBACK_MANUAL, Outcome.MANUAL_FASTER):  # a rest at every waypoint
        return manual_trajectory(move.route, limits)
    if found.knots is None:                 # a polyline route: the interpolating cubic through it
        run = baseline_run(outcome.value, replace(move, limits=limits), found.control_points, bounds)
        return run.trajectory if run.feasible else None
    ctrl = np.asarray(found.control_points, dtype=float)
    path = BSpline(ctrl, len(found.knots) - len(ctrl), found.knots)
    return interpolate(path, profile_path(path, limits))
