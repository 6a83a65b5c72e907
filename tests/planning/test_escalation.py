"""Control points as many as the route needs: auto escalates while the result is infeasible or well above
the route estimate, warm-started from the previous level; a fixed count never escalates."""
import numpy as np
import pytest

from cobotplan.batch.tasks import plan_settings
from cobotplan.model.cell import load_cell
from cobotplan.planning.plan import AUTO_CONTROL_POINTS, plan_move
from cobotplan.planning.stages import verify_move

WALL = load_cell("configs/zoo/window_wall.yaml")


def test_auto_gives_the_levels_and_a_count_fixes_one():
    assert plan_settings(WALL).control_points == AUTO_CONTROL_POINTS
    fixed = load_cell("configs/paper_cell.yaml")
    assert plan_settings(fixed).control_points == (8,)


@pytest.mark.slow
def test_an_escalated_plan_is_verified_and_no_slower_than_any_known_route():
    move = WALL.moves[0]
    settings = plan_settings(WALL, iterations=300)
    plan = plan_move(move, WALL.bounds, settings, np.random.SeedSequence(4))
    assert plan.feasible and verify_move(move, plan.trajectory).ok
    # a level, or a level with every span split in two by the polish (n + n - 3 for cubics)
    assert plan.n_control_points in (0,) + AUTO_CONTROL_POINTS + tuple(2 * n - 3 for n in AUTO_CONTROL_POINTS)
    assert plan.time_s >= plan.lower_bound_s * (1 - 1e-9)
    assert plan.manual_verification.ok and plan.time_s <= plan.manual.duration
    assert np.isfinite(plan.route_estimate_s) and plan.route_estimate_s >= plan.lower_bound_s * (1 - 1e-9)
    if plan.n_control_points > AUTO_CONTROL_POINTS[0]:  # it escalated: the first level was not good enough
        assert plan.knots is not None and plan.control_points.shape[0] == plan.n_control_points
    # what the bends cost: against a straight move as long as the path, profiled on its own
    from cobotplan.path.bspline import BSpline
    from cobotplan.profile.profiler import profile_path

    length = float(plan.trajectory.s[-1])
    unbent = profile_path(BSpline(np.linspace([0.0, 0.0, 0.0], [length, 0.0, 0.0], 8)), move.limits).duration
    assert plan.straight_of_path_s == pytest.approx(unbent, rel=1e-6)
    assert plan.straight_of_path_s < plan.time_s  # the wall's window bends the path
