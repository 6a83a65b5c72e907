"""Routes whose tool path is clear but where an arm link enters a shape's margin, pushed clear by a
local search that sees the links.

The search keeps the tool and its envelope clear, not the links: that is what keeps it fast. Where
the arm cannot follow the fastest route because a link hits a shape, the local evolution strategy
runs again from that route on the move's problem with one more constraint, the links' sweep depth
(arm.sweep: IK at ARM_SAMPLES points, each link's hull surface against the shapes). What it finds is
verified and followed exactly like every other route, and it only wins if it is the fastest the arm
can follow. A start pose with a link already inside a margin is left alone: no path from there helps.
"""
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from cobotplan.model.cell import Move
from cobotplan.optimize.local_es import LocalESSettings, local_es
from cobotplan.optimize.problem import Evaluation
from cobotplan.path._kernels import eval_grid, grid_basis
from cobotplan.planning.problem import MoveProblem
from cobotplan.planning.arm.motion import follow_move, move_sweep
from cobotplan.planning.results import Outcome, Verified
from cobotplan.planning.stages import LOCAL_CHECK_PAD_M, timed

if TYPE_CHECKING:
    from cobotplan.arm.sweep import ArmSweep

ARM_SAMPLES = 24                 # path points the arm's IK tracks per candidate
ARM_REPAIR_EVALUATIONS = 8000    # per start (3000 left random1's R1-2 still blocked; 8000 cleared it)
ARM_REPAIR_STARTS = 2            # the fastest routes a link keeps the arm from following
ARM_REPAIR_LEVEL = 12            # control points of a polyline route's fit
ARM_REPAIR_PASSES = 3            # each from the last's result, padded by what it missed
# a link is centimetres off: bigger steps than the polish's nudges, more coordinates changed at once
ARM_ES = LocalESSettings(initial_step=1e-2, max_step=5e-2, mutation_share=0.5)


class ArmAwareProblem:
    """A move's problem whose violation [m] adds the links' sweep depth and the tool's reach shortfall to
    the tool's. Every candidate is swept, the tool-infeasible too: were they not, a candidate barely
    off the tool's margins would look better than one a link blocks, and the search would drift there.
    The sweep's IK pulls as the arm's does along the move's trajectories, at the pace of the move's speed
    limit (Arm.track), so the joints it sees are those of the route however it is timed."""

    def __init__(self, base: MoveProblem, sweep: "ArmSweep", samples: int = ARM_SAMPLES):
        self.base, self.sweep = base, sweep
        self.dim, self.lower, self.upper = base.dim, base.lower, base.upper
        self.spans, self.basis = grid_basis(base.grid.knots, base.order, base.n_ctrl, np.linspace(0.0, 1.0, samples), 0)

    def points(self, x: np.ndarray) -> np.ndarray:
        out = np.empty((self.spans.shape[0], 1, 3))
        eval_grid(np.ascontiguousarray(self.base.control_points(x)), self.spans, self.basis, out)
        return out[:, 0, :]

    def evaluate(self, X: np.ndarray) -> Evaluation:
        X = np.atleast_2d(X)
        e = self.base.evaluate(X)
        times, violations = e.times.copy(), e.violations.copy()
        for r in range(len(X)):
            v = self.sweep.sweep(self.points(X[r])).violation
            if v > 0:
                times[r], violations[r] = np.inf, violations[r] + v
        return Evaluation(times, violations)


@dataclass(frozen=True)
class ArmRepair:
    found: list[Verified]    # verified for the tool; the caller follows them
    nfev: int


def repair_for_arm(move: Move, starts: list[Verified], problem: MoveProblem, bounds: np.ndarray,
                   rng: np.random.Generator, check_points: int,
                   evaluations: int = ARM_REPAIR_EVALUATIONS) -> ArmRepair:
    """Each start (a verified route: a B-spline, or a polyline it fits first) pushed clear of the
    links' shapes and refined; the results that verify for the tool. Each result is followed exactly,
    slowed where a joint is too fast, as the plan will; where the arm still fails, the search runs again
    from it, with the margins padded further by what the proxy missed."""
    from cobotplan.arm.sweep import SWEEP_PAD_M
    from cobotplan.planning.arm.retime import try_slowing

    found, nfev = [], 0
    for route in starts[:ARM_REPAIR_STARTS]:
        base, x = repair_start(move, route, problem, check_points)
        pad, budget = SWEEP_PAD_M, evaluations
        for _ in range(ARM_REPAIR_PASSES):
            aware = ArmAwareProblem(base.padded(check_points, LOCAL_CHECK_PAD_M), move_sweep(move, pad))
            result = local_es(aware, x, budget, rng, ARM_ES)
            nfev += result.nfev
            candidate = timed(base, result.x) if result.feasible else None
            if candidate is None or not candidate.report.ok:
                break
            found.append(candidate)
            motion = follow_move(move, candidate.trajectory)
            if motion.report.ok:
                break
            slowing = try_slowing(move, candidate, Outcome.ARM_REPAIRED, bounds, motion, follow_move)
            if slowing.slowed is not None or not slowing.last.report.link_blocked:
                break
            x, budget = result.x, evaluations // 2
            pad += max(-slowing.last.report.min_link_clearance_m, 0.0) + SWEEP_PAD_M
    return ArmRepair(found, nfev)


def repair_start(move: Move, route: Verified, problem: MoveProblem, check_points: int):
    """The problem a route is repaired in and the route in it: a B-spline as it is, a polyline fitted."""
    if route.knots is not None:
        base = MoveProblem(move, len(route.control_points), problem.order, problem.bounds, check_points, problem.grid.settings,
                           knots=route.knots)
        return base, route.control_points[1:-1].ravel()
    base = MoveProblem(move, ARM_REPAIR_LEVEL, problem.order, problem.bounds, check_points, problem.grid.settings)
    return base, base.route_seed(route.control_points)
