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
    assert plan.search.level in (0,) + AUTO_CONTROL_POINTS + tuple(2 * n - 3 for n in AUTO_CONTROL_POINTS)
    assert plan.time_s >= plan.bounds.lower_bound_s * (1 - 1e-9)
    assert plan.manual.verification.ok and plan.time_s <= plan.manual.trajectory.duration
    assert np.isfinite(plan.bounds.route_estimate_s) and plan.bounds.route_estimate_s >= plan.bounds.lower_bound_s * (1 - 1e-9)
    if plan.search.level > AUTO_CONTROL_POINTS[0]:  # it escalated: the first level was not good enough
        assert plan.best.knots is not None and plan.best.control_points.shape[0] == plan.search.level
    # what the bends cost: against a straight move as long as the path, profiled on its own
    from cobotplan.path.bspline import BSpline
    from cobotplan.profile.profiler import profile_path

    length = float(plan.trajectory.s[-1])
    unbent = profile_path(BSpline(np.linspace([0.0, 0.0, 0.0], [length, 0.0, 0.0], 8)), move.limits).duration
    assert plan.straight_of_path_s == pytest.approx(unbent, rel=1e-6)
    assert plan.straight_of_path_s < plan.time_s  # the wall's window bends the path


@pytest.mark.slow
def test_the_search_takes_the_shorter_way_round_even_where_the_roadmap_found_the_longer_first(tmp_path):
    # random_cells.py's random6, R1-2: two posts whose margins overlap across the line; the way east of
    # them is some 8 % shorter, but the roadmap's shortest path (seed below) goes west
    cell_file = tmp_path / "posts.yaml"
    cell_file.write_text("""
name: posts
limits: {v_max: 0.2, a_max: 0.2, j_max: 0.5}
robot: {base: [0.0, 0.0, 0.0], min_distance: 0.2, max_reach: 1.1}
bounds: {x: [-0.2, 0.95], y: [-0.75, 0.75], z: [0.05, 0.75]}
obstacles:
- {shape: cylinder, name: west, center: [0.48, -0.271], radius: 0.041, z_min: 0.0, z_max: 0.31, margin: 0.02}
- {shape: cylinder, name: east, center: [0.583, -0.235], radius: 0.039, z_min: 0.0, z_max: 0.439, margin: 0.02}
points: {a: [0.561, -0.043, 0.242], b: [0.523, -0.353, 0.158]}
sequences:
- {name: P, moves: [{start: a, end: b}]}
""")
    cell = load_cell(cell_file)
    plan = plan_move(cell.moves[0], cell.bounds, plan_settings(cell, iterations=300), np.random.SeedSequence(14))
    assert plan.feasible and verify_move(cell.moves[0], plan.trajectory).ok
    assert plan.trajectory.xyz[:, 0].max() > 0.583 + 0.039 + 0.02  # east of the east post
    assert plan.bounds.route_length_m < 0.40
