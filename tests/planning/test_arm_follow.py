"""What the plan says when the arm can follow none of the tool's routes."""
import numpy as np

from cobotplan.config.cell_schema import CellConfig
from cobotplan.model.cell import build_cell
from cobotplan.optimize.abc import ABCSettings
from cobotplan.planning.plan import PlanSettings, plan_move
from cobotplan.planning.results import Outcome
from tests.arm.common import ARM_MINI, over_wrist_lamp

SETTINGS = PlanSettings(control_points=(8,), order=4, check_points=50, iterations=20, abc=ABCSettings(food_sources=8),
                        restarts=1, nelder_mead_evaluations=20)


def test_a_start_pose_with_a_link_in_an_obstacle_is_named_as_why_no_route_helps_and_nothing_is_searched():
    lamp = over_wrist_lamp(ARM_MINI["points"]["P"])
    cell = build_cell(CellConfig.model_validate({**ARM_MINI, "obstacles": ARM_MINI["obstacles"] + [lamp]}))
    plan = plan_move(cell.moves[0], cell.bounds, SETTINGS, np.random.SeedSequence(2))
    assert plan.outcome is Outcome.ARM_INFEASIBLE and not plan.feasible and plan.trajectory is None
    assert plan.failure.startswith("not searched: at the start pose") and "lamp" in plan.failure
    assert plan.search.evaluations == 0 and plan.search.iterations == 0
    # the report still has the move's bounds and its manual route, followed by the arm (and failing alike)
    assert plan.bounds.lower_bound_s > 0 and plan.bounds.route_estimate_s >= plan.bounds.lower_bound_s
    assert plan.manual.arm.report is not None and not plan.manual.arm.report.ok and plan.manual_ok is False
    clear = plan_move(build_cell(CellConfig.model_validate(ARM_MINI)).moves[0], cell.bounds, SETTINGS,
                      np.random.SeedSequence(2))
    assert clear.feasible and clear.failure is None
