"""The stages that carry the README's "never reported as optimal" promise: repair, densify, the polish
and the fallbacks."""
from dataclasses import replace

import numpy as np
import pytest

from cobotplan.baselines.manual import manual_trajectory
from cobotplan.config.cell_schema import CellConfig
from cobotplan.model.cell import build_cell
from cobotplan.optimize.abc import ABCSettings
from cobotplan.planning.plan import PlanSettings, plan_move
from cobotplan.planning.results import Outcome
from cobotplan.planning.problem import MoveProblem
from cobotplan.planning.results import Stage
from cobotplan.planning.stages import candidate_routes, refine_locally, timed, verify_move


def _cell(obstacles, waypoints=(), check_points=50):
    return build_cell(CellConfig.model_validate({
        "name": "stages", "robot": {"base": [0.0, 0.0, 0.0], "min_distance": 0.05, "max_reach": 2.0},
        "bounds": {"x": [-1.0, 1.0], "y": [-1.0, 1.0], "z": [0.0, 1.0]},
        "obstacles": obstacles,
        "points": {"a": [0.2, 0.3, 0.3], "b": [0.8, 0.3, 0.3]},
        "sequences": [{"name": "S", "moves": [{"start": "a", "end": "b", "waypoints": list(waypoints)}]}],
        "check_points": check_points,
    }))


def _settings(cell, iterations):
    return PlanSettings(control_points=(8,), order=4, check_points=cell.config.check_points, iterations=iterations,
                        abc=ABCSettings(food_sources=8), restarts=1, nelder_mead_evaluations=100,
                        densify_iterations=iterations)


# a thin plate across the straight line, between two of its 5 check points
PLATE = {"shape": "box", "name": "plate", "min": [0.44, 0.2, 0.2], "max": [0.445, 0.4, 0.4], "margin": 0.005}


def test_a_path_colliding_between_check_points_is_densified_never_reported():
    cell = _cell([PLATE], check_points=5)
    move = cell.moves[0]
    coarse = MoveProblem(move, 8, 4, cell.bounds, 5)
    straight = coarse.evaluate(coarse.straight_seed()[None, :])
    assert straight.violations[0] == 0.0  # the coarse check sees nothing: the search would stop at once
    plan = plan_move(move, cell.bounds, _settings(cell, 300), np.random.SeedSequence(3))
    assert plan.outcome is Outcome.DENSIFIED and plan.feasible
    assert plan.best.report.ok and verify_move(move, plan.trajectory).ok
    assert plan.time_s > straight.times[0]  # it went around the plate


def test_the_straight_line_is_a_candidate_when_it_verifies():
    cell = _cell([])
    move = cell.moves[0]
    problem = MoveProblem(move, 8, 4, cell.bounds, 50)
    manual = manual_trajectory(move.route, move.limits)
    got = candidate_routes(problem, manual, verify_move(move, manual))[0]
    assert got.outcome is Outcome.FALLBACK_STRAIGHT and got.found.report.ok
    assert np.allclose(got.found.control_points[[0, -1]], [move.start, move.end])


def test_fallback_takes_the_manual_route_when_the_straight_line_collides():
    block = {"shape": "box", "name": "block", "min": [0.45, 0.2, 0.0], "max": [0.55, 0.4, 0.45], "margin": 0.01}
    cell = _cell([block], waypoints=[[0.3, 0.3, 0.6], [0.7, 0.3, 0.6]])
    move = cell.moves[0]
    problem = MoveProblem(move, 8, 4, cell.bounds, 50)
    manual = manual_trajectory(move.route, move.limits)
    report = verify_move(move, manual)
    assert report.ok
    got = candidate_routes(problem, manual, report)
    assert [c.outcome for c in got] == [Outcome.FALLBACK_MANUAL] and got[0].found.trajectory is manual


def test_fallback_reports_infeasible_when_nothing_verifies():
    block = {"shape": "box", "name": "block", "min": [0.45, 0.2, 0.0], "max": [0.55, 0.4, 0.45], "margin": 0.01}
    cell = _cell([block], waypoints=[[0.5, 0.3, 0.47]])  # clear waypoints, but the route clips the block
    move = cell.moves[0]
    manual = manual_trajectory(move.route, move.limits)
    report = verify_move(move, manual)
    assert not report.ok
    assert candidate_routes(MoveProblem(move, 8, 4, cell.bounds, 50), manual, report) == []


@pytest.mark.parametrize("waypoints, outcomes", [([[0.3, 0.3, 0.5], [0.6, 0.3, 0.5]],
                                                  {Outcome.FALLBACK_MANUAL, Outcome.FALLBACK_ROADMAP}),
                                                 ([], {Outcome.FALLBACK_ROADMAP})])
def test_a_search_result_that_fails_verification_is_never_reported(waypoints, outcomes):
    """No repair or densified search allowed: the coarse check passes the straight line through the plate, the
    setpoint check catches it, and the move falls back to the fastest verified route: the manual one or
    the roadmap's (found around the plate)."""
    cell = _cell([PLATE], waypoints=waypoints, check_points=5)
    move = cell.moves[0]
    settings = replace(_settings(cell, 300), densify_attempts=0, repair_evaluations=0)
    plan = plan_move(move, cell.bounds, settings, np.random.SeedSequence(3))
    assert plan.outcome in outcomes and plan.best.report.ok and verify_move(move, plan.trajectory).ok
    if plan.outcome is Outcome.FALLBACK_MANUAL:
        assert plan.trajectory is plan.manual
    if plan.manual.verification.ok:
        assert plan.time_s <= plan.manual.trajectory.duration


def test_a_path_grazing_an_obstacle_is_pushed_clear_by_the_local_repair():
    """The straight line cuts 2 mm into a ball's margin: the repair (the local search on the densified
    problem) moves it clear with a small detour, and what it returns verifies."""
    ball = {"shape": "sphere", "name": "ball", "center": [0.5, 0.3, 0.3 - 0.058], "radius": 0.05, "margin": 0.01}
    cell = _cell([ball])
    move = cell.moves[0]
    problem = MoveProblem(move, 8, 4, cell.bounds, 50)
    x = problem.straight_seed()
    assert problem.padded(400, 1e-4).evaluate(x[None, :]).violations[0] > 0
    repaired = refine_locally(problem, x, np.random.default_rng(0), check_points=400, evaluations=8000,
                              stage=Stage.REPAIRED)
    assert repaired.stage is Stage.REPAIRED and repaired.feasible and repaired.nfev <= 8000
    found = timed(repaired.problem, repaired.x)
    assert found.report.ok
    assert problem.straight_time() < found.trajectory.duration < 1.02 * problem.straight_time()


@pytest.mark.parametrize("levels", [(8,), (8, 12)])
def test_the_polish_only_ever_speeds_a_result_up_and_keeps_a_fixed_count(levels):
    """The same seed with and without the polish: the same search, then a result at least as fast,
    verified; with one fixed count the count stays, with levels every span may be split in two."""
    block = {"shape": "box", "name": "block", "min": [0.45, 0.2, 0.0], "max": [0.55, 0.4, 0.45], "margin": 0.01}
    cell = _cell([block], waypoints=[[0.3, 0.3, 0.6], [0.7, 0.3, 0.6]])
    move = cell.moves[0]
    settings = replace(_settings(cell, 300), control_points=levels)
    plain = plan_move(move, cell.bounds, replace(settings, polish_evaluations=0), np.random.SeedSequence(5))
    polished = plan_move(move, cell.bounds, replace(settings, polish_evaluations=4000), np.random.SeedSequence(5))
    assert plain.feasible and polished.best.report.ok and verify_move(move, polished.trajectory).ok
    assert polished.time_s <= plain.time_s
    assert polished.search.evaluations > plain.search.evaluations
    if len(levels) == 1:
        assert polished.search.level in (0, 8)
    elif polished.time_s < plain.time_s:
        assert polished.search.level == 2 * plain.search.level - 3  # a knot in each of its n - 3 spans


class _Counted(MoveProblem):
    """A MoveProblem that counts the paths it evaluates."""

    rows = 0

    def evaluate(self, X):
        self.rows += np.atleast_2d(X).shape[0]
        return super().evaluate(X)


@pytest.mark.parametrize("restarts", [1, 3])
def test_a_search_counts_the_evaluations_and_cycles_of_every_restart(restarts):
    from cobotplan.optimize.termination import Termination
    from cobotplan.planning.stages import SearchSettings, search

    block = {"shape": "box", "name": "block", "min": [0.45, 0.2, 0.0], "max": [0.55, 0.4, 0.45], "margin": 0.01}
    cell = _cell([block])
    problem = _Counted(cell.moves[0], 8, 4, cell.bounds, 50)
    settings = SearchSettings(restarts=restarts, abc=ABCSettings(food_sources=8), nelder_mead_evaluations=50)
    result = search(problem, settings, Termination(30), np.random.default_rng(4), [problem.straight_seed()])
    assert result.nfev == problem.rows  # the runs not kept were spent too
    assert result.nit == 30 * restarts


def test_a_colony_that_slips_through_a_plate_between_check_points_is_stopped_with_a_best_that_passes():
    from cobotplan.optimize.result import Status
    from cobotplan.optimize.termination import Termination
    from cobotplan.planning.stages import SearchSettings, search

    cell = _cell([{**PLATE, "margin": 0.02}], waypoints=[[0.44, 0.3, 0.5]], check_points=8)
    move = cell.moves[0]
    problem = MoveProblem(move, 8, 4, cell.bounds, 8)
    over = problem.route_seed(move.route)
    assert problem.audit().passes(over) and problem.evaluate(over).violations[0] == 0.0
    settings = SearchSettings(restarts=1, abc=ABCSettings(food_sources=8), nelder_mead_evaluations=300)
    result = search(problem, settings, Termination(4000), np.random.default_rng(2), [over])
    assert result.search.status is Status.AUDIT_FAILED  # the colony found a way through the plate ...
    assert result.feasible and problem.audit().passes(result.x)  # ... and kept the best from before it
    assert result.fun <= problem.evaluate(over).times[0]


def test_a_nelder_mead_step_through_a_plate_is_not_kept_and_its_evaluations_count():
    from cobotplan.optimize.neldermead import refine
    from cobotplan.optimize.termination import Termination
    from cobotplan.planning.stages import SearchSettings, search

    cell = _cell([{**PLATE, "margin": 0.02}], waypoints=[[0.44, 0.3, 0.5]], check_points=8)
    problem = MoveProblem(cell.moves[0], 8, 4, cell.bounds, 8)
    over = problem.route_seed(cell.moves[0].route)
    settings = SearchSettings(restarts=1, abc=ABCSettings(food_sources=8), nelder_mead_evaluations=2000)
    result = search(problem, settings, Termination(1), np.random.default_rng(2), [over])
    assert not problem.audit().passes(refine(problem, result.search.x, 2000).x)  # Nelder-Mead alone slips through
    assert not result.improved and problem.audit().passes(result.x)
    assert result.nfev == result.search.nfev + result.refinement.nfev and result.refinement.nfev > 1000
