"""Routes the arm follows only slowed, reshaped so that its joints need less slowing.

Slowing (planning.arm.retime) keeps the path the tool's search chose and stretches its time until no joint
is too fast. At fast limits that can cost more than a longer path would: near a singular pose the
joints turn fast for a small motion of the tool, however straight it is. Where the fastest route
the arm follows takes more than PACE_REPAIR_ABOVE times the fastest route on which a joint was too fast
(that route slowed, or a slower route the arm follows as timed), or where no route serves and a joint
was too fast on one, a local search runs from the fastest such route with an objective that sees the
joints: the path's time times the stretch its joints would need, estimated from IK at PACE_SAMPLES
points (the rate of each joint per metre of tool path, times the tool's speed limit, against the joint
speed limits; the same for acceleration). The links' sweep and the manipulability threshold are
constraints. What it finds is verified, followed and slowed exactly like every other route, and wins
only if it is the fastest the arm follows.
"""
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from cobotplan.model.cell import Move
from cobotplan.optimize.problem import Evaluation
from cobotplan.planning.arm.repair import ARM_ES, ArmAwareProblem, repair_start
from cobotplan.planning.problem import MoveProblem
from cobotplan.planning.arm.motion import move_sweep
from cobotplan.planning.results import Verified
from cobotplan.planning.stages import LOCAL_CHECK_PAD_M, timed

if TYPE_CHECKING:
    from cobotplan.arm.sweep import ArmSweep

PACE_SAMPLES = 64                  # path points the IK tracks per candidate (32 missed the test cell's gain)
PACE_REPAIR_ABOVE = 1.05           # the joints costing more than this is worth a search for a route that needs less
PACE_REPAIR_EVALUATIONS = 4000     # per start
# from the fastest route on which a joint was too fast (a second start gave the same figures on the paper
# cell at fast limits, in twice the time)
PACE_REPAIR_STARTS = 1


def joint_stretch(points: np.ndarray, joints: np.ndarray, speed_limit: np.ndarray, acceleration_limit: np.ndarray,
                  v_max: float, a_max: float) -> float:
    """The time stretch (>= 1) the joints would need along points if the tool ran at v_max and a_max:
    |dq/ds| v_max against the speed limits, |d2q/ds2| v_max^2 + |dq/ds| a_max against the acceleration
    limits (k^2 divides the latter). Finite differences over the points' own spacing."""
    ds = np.linalg.norm(np.diff(points, axis=0), axis=1)
    keep = ds > 1e-9
    if keep.sum() < 2:
        return 1.0
    dq = np.diff(joints, axis=0)[keep] / ds[keep, None]             # per segment
    mid = np.cumsum(ds)[keep] - 0.5 * ds[keep]
    d2q = np.diff(dq, axis=0) / np.maximum(np.diff(mid), 1e-9)[:, None]
    rate = np.abs(dq)
    speed = float(np.max(rate * v_max / speed_limit))
    curving = np.abs(d2q) * v_max**2 + np.maximum(rate[1:], rate[:-1]) * a_max
    acceleration = float(np.sqrt(np.max(curving / acceleration_limit)))
    return max(1.0, speed, acceleration)


class JointPacedProblem(ArmAwareProblem):
    """The arm-aware problem (its samples and links' sweep) whose time is multiplied by the joints'
    estimated stretch (joint_stretch) and whose violation also adds the manipulability shortfall [m^3]
    at the samples. (The time plus what slowing only where the joints bind would add, or the lower of
    the two, ranked routes worse: on the paper cell at fast limits 21.830 s against 20.855 s, measured
    before polyline routes were capped too.)"""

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
                times[r] *= joint_stretch(points, joints, arm.speed_limit, arm.acceleration_limit, self.v_max,
                                          self.a_max)
        return Evaluation(times, violations)


@dataclass(frozen=True)
class PaceRepair:
    found: list[Verified]    # verified for the tool; the caller follows them
    nfev: int


def repair_for_pace(move: Move, starts: list[Verified], problem: MoveProblem, rng: np.random.Generator,
                    check_points: int, evaluations: int = PACE_REPAIR_EVALUATIONS) -> PaceRepair:
    """From each start (a verified route on which a joint was too fast), a local search for a route whose
    time, stretched as its joints need, is shorter; the results that verify for the tool."""
    from cobotplan.optimize.local_es import local_es

    found, nfev = [], 0
    for route in starts[:PACE_REPAIR_STARTS]:
        base, x = repair_start(move, route, problem, check_points)
        paced = JointPacedProblem(base.padded(check_points, LOCAL_CHECK_PAD_M), move_sweep(move))
        result = local_es(paced, x, evaluations, rng, ARM_ES)
        nfev += result.nfev
        candidate = timed(base, result.x) if result.feasible else None
        if candidate is not None and candidate.report.ok:
            found.append(candidate)
    return PaceRepair(found, nfev)
