"""The roadmap finds collision-free routes for blocked moves, deterministically, and pulls them tight."""
import numpy as np

from cobotplan.model.cell import load_cell
from cobotplan.planning.roadmap import segment_clear, shortest_route

WALL = load_cell("configs/zoo/window_wall.yaml")


def _clear(route, keepouts):
    return all(segment_clear(keepouts, a, b, 1e-3) for a, b in zip(route[:-1], route[1:]))


def test_a_route_through_the_window_is_clear_and_tight():
    move = WALL.moves[0]
    route = shortest_route(move.start, move.end, WALL.bounds, move.keepouts, np.random.default_rng(5))
    assert route is not None and route.points.shape[0] > 2
    assert _clear(route.points, move.keepouts) and _clear(route.taut, move.keepouts)
    straight = float(np.linalg.norm(move.end - move.start))
    assert straight < route.taut_length_m <= route.length_m
    # through the window: the wall is crossed where it is open
    crossing = [p for a, b in zip(route.taut[:-1], route.taut[1:]) for p in np.linspace(a, b, 400) if 0.30 <= p[0] <= 0.33]
    assert crossing and all(0.10 <= p[1] <= 0.30 and 0.35 <= p[2] <= 0.55 for p in crossing)


def test_the_same_seed_gives_the_same_route():
    move = WALL.moves[0]
    a = shortest_route(move.start, move.end, WALL.bounds, move.keepouts, np.random.default_rng(9))
    b = shortest_route(move.start, move.end, WALL.bounds, move.keepouts, np.random.default_rng(9))
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.taut, b.taut)


def test_a_free_move_is_its_straight_line():
    move = WALL.moves[1]
    route = shortest_route(move.start, move.end, WALL.bounds, move.keepouts, np.random.default_rng(1))
    assert route.points.shape[0] == 2 and route.length_m == float(np.linalg.norm(move.end - move.start))


def test_an_enclosed_goal_has_no_route():
    from cobotplan.geometry.shapes import KeepOuts, Role, Shape, ShapeKind

    # a closed room around the goal, taller than the search space (x0, y0, x1, y1)
    walls = [(0.30, -0.20, 0.35, 0.20), (0.85, -0.20, 0.90, 0.20), (0.30, -0.25, 0.90, -0.20), (0.30, 0.20, 0.90, 0.25)]
    shapes = tuple(Shape(f"w{k}", ShapeKind.BOX, (x0, y0, -0.1, x1, y1, 1.1), 0.01, Role.OBSTACLE)
                   for k, (x0, y0, x1, y1) in enumerate(walls))
    bounds = np.array([[-1.0, 1.0], [-1.0, 1.0], [0.0, 1.0]])
    assert shortest_route(np.array([-0.5, 0.0, 0.5]), np.array([0.6, 0.0, 0.5]), bounds, KeepOuts(shapes),
                          np.random.default_rng(1)) is None
