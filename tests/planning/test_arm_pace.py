"""A route the arm follows only slowed is reshaped so that its joints need less slowing."""
from dataclasses import replace

import numpy as np
import pytest

from cobotplan.batch.tasks import plan_settings
from cobotplan.config.cell_schema import CellConfig
from cobotplan.model.cell import build_cell
from cobotplan.planning.arm.pace import joint_stretch
from cobotplan.planning.plan import plan_move
from cobotplan.planning.results import Outcome
from cobotplan.planning.stages import verify_move
from tests.arm.common import ARM_MINI

SPEED_LIMIT = np.array([1.0, 2.0])
ACCELERATION_LIMIT = np.array([4.0, 4.0])


def _line(n: int = 201, length: float = 0.5) -> tuple[np.ndarray, np.ndarray]:
    s = np.linspace(0.0, length, n)
    return s, np.column_stack([s, np.zeros(n), np.zeros(n)])


def test_joints_turning_at_a_constant_rate_per_metre_need_that_rate_times_the_speed_against_their_limit():
    s, points = _line()
    joints = np.column_stack([3.0 * s, 1.0 * s])             # rad per metre of tool path
    # joint 0: 3 rad/m x 1 m/s against 1 rad/s; acceleration: 3 rad/m x 2 m/s^2 against 4 rad/s^2
    assert joint_stretch(points, joints, SPEED_LIMIT, ACCELERATION_LIMIT, 1.0, 2.0) == pytest.approx(3.0)
    assert joint_stretch(points, joints, SPEED_LIMIT, ACCELERATION_LIMIT, 0.2, 2.0) == pytest.approx(np.sqrt(1.5))
    assert joint_stretch(points, joints, SPEED_LIMIT, ACCELERATION_LIMIT, 0.2, 0.2) == 1.0   # within every limit


def test_a_joint_path_that_curves_needs_its_curvature_times_the_speed_squared_against_the_acceleration_limit():
    s, points = _line()
    joints = np.column_stack([8.0 * s**2, np.zeros_like(s)])  # d2q/ds2 = 16 rad/m^2, dq/ds up to 8 rad/m
    expected = np.sqrt((16.0 * 0.5**2 + 8.0 * 0.1) / 4.0)     # at v 0.5 m/s, a 0.1 m/s^2 (speed: 8 x 0.5 / 1 = 4)
    assert joint_stretch(points, joints, SPEED_LIMIT, ACCELERATION_LIMIT, 0.5, 0.1) == pytest.approx(4.0, rel=1e-2)
    assert joint_stretch(points, joints, SPEED_LIMIT, ACCELERATION_LIMIT, 0.1, 10.0) == pytest.approx(
        np.sqrt((16.0 * 0.1**2 + 8.0 * 10.0) / 4.0), rel=1e-2)
    assert expected < 4.0   # the first case is speed-bound


def test_points_that_do_not_move_need_no_stretch():
    points = np.zeros((5, 3))
    assert joint_stretch(points, np.ones((5, 2)), SPEED_LIMIT, ACCELERATION_LIMIT, 1.0, 1.0) == 1.0


@pytest.fixture(scope="module")
def fast_mini():
    return build_cell(CellConfig.model_validate({**ARM_MINI, "limits": {"v_max": 1.0, "a_max": 2.0, "j_max": 10.0}}))


def test_a_move_the_arm_follows_only_slowed_gets_a_faster_route_it_follows_and_none_without_the_search(fast_mini):
    move = fast_mini.moves[0]   # P to Q round the base: at 1 m/s the joints need it slowed
    settings = plan_settings(fast_mini)
    seed = np.random.SeedSequence(1)
    without = plan_move(move, fast_mini.bounds, replace(settings, pace_repair_evaluations=0), seed)
    paced = plan_move(move, fast_mini.bounds, replace(settings, pace_repair_evaluations=4000), seed)
    assert without.feasible and without.stretch > 1.1
    assert paced.feasible and paced.outcome is Outcome.ARM_REPAIRED
    # slowing only where the joints bind already gains most (1.848 -> 1.623 s); the search still beats it
    assert paced.time_s < without.time_s
    assert paced.stretch < without.stretch
    assert paced.arm.report.ok and verify_move(move, paced.trajectory).ok


def test_a_route_whose_elbow_meets_a_lamp_gets_one_past_it_that_the_arm_follows():
    """The case test_retime reports as a failure with every search off: the pace search's links sweep
    keeps the elbow off the lamp, and its route is followed at every setpoint."""
    from cobotplan.optimize.abc import ABCSettings
    from cobotplan.planning.plan import PlanSettings
    from tests.planning.test_retime import _lamp_where_the_elbow_passes

    lit = _lamp_where_the_elbow_passes()
    settings = PlanSettings(control_points=(8,), order=4, check_points=50, iterations=20,
                            abc=ABCSettings(food_sources=8), restarts=1, nelder_mead_evaluations=20,
                            arm_repair_evaluations=0, other_start_poses=0)
    plan = plan_move(lit.moves[0], lit.bounds, settings, np.random.SeedSequence(5))
    assert plan.feasible and plan.outcome is Outcome.ARM_REPAIRED, plan.outcome_text
    assert plan.arm.report.ok and verify_move(lit.moves[0], plan.trajectory).ok
