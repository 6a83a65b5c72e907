"""The RRT* baseline: OMPL's RRT* (and its path simplifier) on the optimiser's collision model.

States are points of the tool; a state is valid when it is inside the search
bounds and every signed distance clears its margin, exactly as the optimiser's
check points. Motions are checked at a resolution finer than the smallest
positive clearance margin. Planning stops after a number of iterations (not a
time budget, which would not be reproducible).

OMPL seeds one process-wide generator once, before its first use, so each
planning query runs in a fresh process: the same seed then gives the same path
whatever else ran before.
"""
import time
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, kw_only=True)
class RRTSettings:
    iterations: int = 20_000      # RRT* iterations per move
    range_m: float = 0.05         # longest tree edge [m]
    goal_bias: float = 0.05       # probability of sampling the goal
    resolution_m: float | None = None  # motion check step [m]; default a quarter of the smallest margin


@dataclass(frozen=True)
class RRTQuery:
    """Plain data for the planning process: no cobotplan objects cross the process boundary."""

    move: str
    start: np.ndarray
    end: np.ndarray
    bounds: np.ndarray      # (3, 2) [m]
    kinds: np.ndarray
    params: np.ndarray
    grid: np.ndarray        # the meshes' distance grids (geometry.shapes.KeepOuts.grid)
    margins: np.ndarray
    settings: RRTSettings
    seed: int               # OMPL's seed (> 0)


@dataclass
class RRTResult:
    move: str
    waypoints: np.ndarray | None   # RRT* path, start to end
    shortcut: np.ndarray | None    # the same path after OMPL's PathSimplifier.simplifyMax
    iterations: int
    message: str
    wall_s: float


def resolution(settings: RRTSettings, margins: np.ndarray) -> float:
    if settings.resolution_m is not None:
        return settings.resolution_m
    positive = margins[margins > 0]
    return float(max(min(positive.min() if positive.size else 0.01, 0.01) / 4.0, 1e-4))


def state_validity(query: RRTQuery):
    """OMPL's state validity test: inside the bounds and every margin clear (the optimiser's check)."""
    from cobotplan.geometry._sdf import violation

    point = np.empty((1, 3))
    (x_lo, x_hi), (y_lo, y_hi), (z_lo, z_hi) = np.asarray(query.bounds, dtype=float).tolist()
    kinds, params, grid, margins = query.kinds, query.params, query.grid, query.margins

    def valid(state) -> bool:
        # OMPL calls this some 40 times an iteration: plain float tests, no numpy reductions
        x, y, z = state[0], state[1], state[2]
        if not (x_lo <= x <= x_hi and y_lo <= y <= y_hi and z_lo <= z <= z_hi):
            return False
        point[0, 0], point[0, 1], point[0, 2] = x, y, z
        return violation(point, kinds, params, grid, margins) == 0.0

    return valid


def plan(query: RRTQuery) -> RRTResult:
    """One RRT* query. Call it in a fresh process (the batch's fresh_process_map, as compare does) for reproducible results."""
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    t0 = time.perf_counter()
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    ou.RNG.setSeed(int(query.seed))
    space = ob.RealVectorStateSpace(3)
    bounds = ob.RealVectorBounds(3)
    for k in range(3):
        bounds.setLow(k, float(query.bounds[k, 0]))
        bounds.setHigh(k, float(query.bounds[k, 1]))
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(state_validity(query))
    si.setStateValidityCheckingResolution(resolution(query.settings, query.margins) / space.getMaximumExtent())
    si.setup()
    start, goal = space.allocState(), space.allocState()
    for k in range(3):
        start[k], goal[k] = float(query.start[k]), float(query.end[k])
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(start, goal, 1e-9)
    pdef.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    planner = og.RRTstar(si)
    planner.setRange(query.settings.range_m)
    planner.setGoalBias(query.settings.goal_bias)
    planner.setProblemDefinition(pdef)
    planner.setup()
    budget = query.settings.iterations
    status = planner.solve(ob.PlannerTerminationCondition(lambda: planner.numIterations() >= budget))
    nit = int(planner.numIterations())
    if not pdef.hasExactSolution():
        return RRTResult(query.move, None, None, nit, f"no exact solution in {nit} iterations ({status})",
                         time.perf_counter() - t0)
    path = pdef.getSolutionPath()
    states = lambda p: np.array([[p.getState(i)[k] for k in range(3)] for i in range(p.getStateCount())])
    raw = states(path)
    og.PathSimplifier(si).simplifyMax(path)
    return RRTResult(query.move, raw, states(path), nit, f"exact solution in {nit} iterations",
                     time.perf_counter() - t0)
