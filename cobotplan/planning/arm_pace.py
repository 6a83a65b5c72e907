"""Routes the arm follows only slowed, reshaped so that its joints need less slowing.

Slowing (planning.retime) keeps the path the tool's search chose and stretches its time until no joint
is too fast. At fast limits that can cost more than a longer path would: near a singular pose the
joints turn fast for a small motion of the tool, however straight it is. Where the fastest route
the arm follows takes more than PACE_REPAIR_ABOVE times the fastest route on which a joint was too fast
(that route slowed, or a slower route the arm follows as timed), or where no route serves and a joint
was too fast on one, a local search runs from the fastest such route with an objective that sees the
joints, estimated from IK at PACE_SAMPLES points: the lower of the path's time times the stretch its
joints would need (the rate of each joint per metre of tool path, times the tool's speed limit, against
the joint speed limits; the same for acceleration) and its time plus what slowing only where they bind
would add (joint_delay), as slowing (planning.retime) takes the faster of those two ways. The links'
sweep and the manipulability threshold are constraints. What it finds is verified, followed and slowed exactly like every other route, and wins
only if it is the fastest the arm follows.
"""
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from cobotplan.model.cell import Move
from cobotplan.optimize.problem import Evaluation
from cobotplan.planning.arm_repair import ARM_ES, ArmAwareProblem, repair_start
from cobotplan.planning.problem import MoveProblem
from cobotplan.planning.stages import LOCAL_CHECK_PAD_M, Verified, timed

if TYPE_CHECKING:
    from cobotplan.arm.sweep import ArmSweep

PACE_SAMPLES = 64                  # path points the IK tracks per candidate (32 missed the test cell's gain)
PACE_REPAIR_ABOVE = 1.05           # the joints costing more than this is worth a search for a route that needs less
PACE_REPAIR_EVALUATIONS = 4000     # per start
# from the fastest route on which a joint was too fast (a second start gave the same figures on the paper
# cell at fast limits, in twice the time)
PACE_REPAIR_STARTS = 1


@dataclass(frozen=True)
class _JointRates:
    """Over the segments of a path that move: their lengths [m], dq/ds per segment [rad/m] and d2q/ds2
    between segments [rad/m^2]."""

    ds: np.ndarray
    dq: np.ndarray
    d2q: np.ndarray


def _joint_rates(points: np.ndarray, joints: np.ndarray) -> _JointRates | None:
    """The joints' rates along points (finite differences over their own spacing); None where fewer than
    two segments move."""
    ds = np.linalg.norm(np.diff(points, axis=0), axis=1)
    keep = ds > 1e-9
    if keep.sum() < 2:
        return None
    dq = np.diff(joints, axis=0)[keep] / ds[keep, None]
    mid = np.cumsum(ds)[keep] - 0.5 * ds[keep]
    d2q = np.diff(dq, axis=0) / np.maximum(np.diff(mid), 1e-9)[:, None]
    return _JointRates(ds[keep], dq, d2q)


def joint_stretch(points: np.ndarray, joints: np.ndarray, speed_limit: np.ndarray, acceleration_limit: np.ndarray,
                  v_max: float, a_max: float) -> float:
    """The time stretch (>= 1) the joints would need along points if the tool ran at v_max and a_max:
    |dq/ds| v_max against the speed limits, |d2q/ds2| v_max^2 + |dq/ds| a_max against the acceleration
    limits (k^2 divides the latter). Finite differences over the points' own spacing."""
    along = _joint_rates(points, joints)
    if along is None:
        return 1.0
    dq, d2q = along.dq, along.d2q
    rate = np.abs(dq)
    speed = float(np.max(rate * v_max / speed_limit))
    curving = np.abs(d2q) * v_max**2 + np.maximum(rate[1:], rate[:-1]) * a_max
    acceleration = float(np.sqrt(np.max(curving / acceleration_limit)))
    return max(1.0, speed, acceleration)


def joint_delay(points: np.ndarray, joints: np.ndarray, speed_limit: np.ndarray, acceleration_limit: np.ndarray,
                v_max: float) -> float:
    """The time [s] the tool would lose along points slowed only where the joints bind (retime.joint_caps):
    each segment crossed at the joints' bound speed (retime.joint_bound_speed) instead of v_max, where
    that is lower. Finite differences over the points' own spacing."""
    from cobotplan.planning.retime import joint_bound_speed

    along = _joint_rates(points, joints)
    if along is None:
        return 0.0
    ds, dq, d2q = along.ds, along.dq, along.d2q
    bend = np.vstack([np.abs(d2q[:1]), np.maximum(np.abs(d2q[1:]), np.abs(d2q[:-1])), np.abs(d2q[-1:])])
    bound = joint_bound_speed(np.abs(dq), bend, speed_limit, acceleration_limit)
    return float(np.sum(ds * np.maximum(1.0 / bound - 1.0 / v_max, 0.0)))


class JointPacedProblem(ArmAwareProblem):
    """The arm-aware problem (its samples and links' sweep) whose time is what the joints would make it:
    the lower of the time stretched as they need (joint_stretch) and the time plus what slowing only
    where they bind would cost (joint_delay), as slowing takes the faster of the two; its violation also
    adds the manipulability shortfall [m^3] at the samples."""

    def __init__(self, base: MoveProblem, sweep: "ArmSweep", samples: int = PACE_SAMPLES):
        super().__init__(base, sweep, samples)
        self.v_max, self.a_max = base.move.limits.v_max, base.move.limits.a_max

    def evaluate(self, X: np.ndarray) -> Evaluation:
        from cobotplan.arm import _kinematics

        X = np.atleast_2d(X)
        e = self.base.evaluate(X)
        times, violations = e.times.copy(), e.violations.copy()
        arm = self.sweep.arm
        for r in range(len(X)):
            points = self.points(X[r])
            joints, residuals = self.sweep.joints(points)
            v = self.sweep.depth(joints, residuals).violation
            manip = _kinematics.manipulabilities(joints, arm.placements, arm.axes, arm.tool, arm.fixed_yaw)
            v += float(np.sum(np.maximum(arm.min_manipulability - manip, 0.0)))
            if v > 0:
                times[r], violations[r] = np.inf, violations[r] + v
            elif np.isfinite(times[r]):
                stretched = times[r] * joint_stretch(points, joints, arm.speed_limit, arm.acceleration_limit,
                                                     self.v_max, self.a_max)
                delayed = times[r] + joint_delay(points, joints, arm.speed_limit, arm.acceleration_limit, self.v_max)
                times[r] = min(stretched, delayed)
        return Evaluation(times, violations)


@dataclass(frozen=True)
class PaceRepair:
    found: list[Verified]    # verified for the tool; the caller follows them
    nfev: int


def repair_for_pace(move: Move, starts: list[Verified], problem: MoveProblem, rng: np.random.Generator,
                    check_points: int, evaluations: int = PACE_REPAIR_EVALUATIONS) -> PaceRepair:
    """From each start (a verified route on which a joint was too fast), a local search for a route whose
    time, stretched as its joints need, is shorter; the results that verify for the tool."""
    from cobotplan.arm.sweep import ArmSweep
    from cobotplan.optimize.local_es import local_es

    found, nfev = [], 0
    for route in starts[:PACE_REPAIR_STARTS]:
        base, x = repair_start(move, route, problem, check_points)
        sweep = ArmSweep.along(move.arm, move.keepouts.shapes, route.trajectory.t, route.trajectory.xyz)
        paced = JointPacedProblem(base.padded(check_points, LOCAL_CHECK_PAD_M), sweep)
        result = local_es(paced, x, evaluations, rng, ARM_ES)
        nfev += result.nfev
        candidate = timed(base, result.x) if result.feasible else None
        if candidate is not None and candidate.report.ok:
            found.append(candidate)
    return PaceRepair(found, nfev)
