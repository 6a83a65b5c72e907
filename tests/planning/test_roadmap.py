"""The roadmap finds collision-free routes for blocked moves, deterministically, and pulls them tight."""
import numpy as np

from cobotplan.model.cell import load_cell
from cobotplan.geometry.shapes import KeepOuts, Role, Shape, ShapeKind
from cobotplan.planning.roadmap import distinct_routes, segment_clear

WALL = load_cell("configs/zoo/window_wall.yaml")


def _clear(route, keepouts):
    return all(segment_clear(keepouts, a, b, 1e-3) for a, b in zip(route[:-1], route[1:]))


def test_a_route_through_the_window_is_clear_and_tight():
    move = WALL.moves[0]
    route = distinct_routes(move.start, move.end, WALL.bounds, move.keepouts, np.random.default_rng(5))[0]
    assert route is not None and route.points.shape[0] > 2
    assert _clear(route.points, move.keepouts) and _clear(route.taut, move.keepouts)
    straight = float(np.linalg.norm(move.end - move.start))
    assert straight < route.taut_length_m <= route.length_m
    # through the window: the wall is crossed where it is open
    crossing = [p for a, b in zip(route.taut[:-1], route.taut[1:]) for p in np.linspace(a, b, 400) if 0.30 <= p[0] <= 0.33]
    assert crossing and all(0.10 <= p[1] <= 0.30 and 0.35 <= p[2] <= 0.55 for p in crossing)


def test_the_same_seed_gives_the_same_route():
    move = WALL.moves[0]
    a = distinct_routes(move.start, move.end, WALL.bounds, move.keepouts, np.random.default_rng(9))[0]
    b = distinct_routes(move.start, move.end, WALL.bounds, move.keepouts, np.random.default_rng(9))[0]
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.taut, b.taut)


def test_a_free_move_is_its_straight_line():
    move = WALL.moves[1]
    route = distinct_routes(move.start, move.end, WALL.bounds, move.keepouts, np.random.default_rng(1))[0]
    assert route.points.shape[0] == 2 and route.length_m == float(np.linalg.norm(move.end - move.start))


def test_an_enclosed_goal_has_no_route():
    # a closed room around the goal, taller than the search space (x0, y0, x1, y1)
    walls = [(0.30, -0.20, 0.35, 0.20), (0.85, -0.20, 0.90, 0.20), (0.30, -0.25, 0.90, -0.20), (0.30, 0.20, 0.90, 0.25)]
    shapes = tuple(Shape(f"w{k}", ShapeKind.BOX, (x0, y0, -0.1, x1, y1, 1.1), 0.01, Role.OBSTACLE)
                   for k, (x0, y0, x1, y1) in enumerate(walls))
    bounds = np.array([[-1.0, 1.0], [-1.0, 1.0], [0.0, 1.0]])
    assert distinct_routes(np.array([-0.5, 0.0, 0.5]), np.array([0.6, 0.0, 0.5]), bounds, KeepOuts(shapes),
                           np.random.default_rng(1)) == ()


# Two posts whose margins overlap across the line (random_cells.py's random6, R1-2): the way round the
# east post is shorter once pulled tight, but the roadmap's shortest path goes west for some seeds.
POSTS = KeepOuts((Shape("west", ShapeKind.CYLINDER, (0.48, -0.271, 0.041, 0.0, 0.31), 0.02, Role.OBSTACLE),
                  Shape("east", ShapeKind.CYLINDER, (0.583, -0.235, 0.039, 0.0, 0.439), 0.02, Role.OBSTACLE)))
POSTS_MOVE = np.array([0.561, -0.043, 0.242]), np.array([0.523, -0.353, 0.158])
POSTS_BOUNDS = np.array([[-0.2, 0.95], [-0.75, 0.75], [0.05, 0.75]])


def _round_a_post(p, q, centre, radius):
    """The shortest path from p to q round the east side of a vertical post (tall enough): tangent, arc,
    tangent in the plane, with the height changing evenly along it."""
    (p2, q2), c = (np.asarray(p[:2]), np.asarray(q[:2])), np.asarray(centre)
    d1, d2 = np.linalg.norm(p2 - c), np.linalg.norm(q2 - c)
    clockwise = (np.arctan2(*(p2 - c)[::-1]) - np.arctan2(*(q2 - c)[::-1])) % (2 * np.pi)
    arc = clockwise - np.arccos(radius / d1) - np.arccos(radius / d2)
    flat = np.sqrt(d1 ** 2 - radius ** 2) + np.sqrt(d2 ** 2 - radius ** 2) + radius * arc
    return float(np.hypot(flat, q[2] - p[2]))


def test_the_shortest_way_round_comes_first_and_is_pulled_tight_whichever_way_the_roadmap_found_first():
    from cobotplan.planning.roadmap import TAUT_CLEARANCE_M

    shortest = _round_a_post(*POSTS_MOVE, (0.583, -0.235), 0.039 + 0.02)
    kept_off = _round_a_post(*POSTS_MOVE, (0.583, -0.235), 0.039 + 0.02 + TAUT_CLEARANCE_M)
    for seed in range(6):
        routes = distinct_routes(*POSTS_MOVE, POSTS_BOUNDS, POSTS, np.random.default_rng(seed))
        assert len(routes) >= 2
        lengths = [r.taut_length_m for r in routes]
        assert lengths == sorted(lengths)
        # the first goes east of the east post, as short as the way round it, kept off by the band's clearance
        assert max(p[0] for p in routes[0].taut) > 0.583 + 0.039 + 0.02, f"seed {seed}"
        assert shortest - 1e-6 < lengths[0] < kept_off + 1.5e-3, f"seed {seed}: {lengths[0]} vs {kept_off}"


def test_a_band_does_not_cut_through_a_thin_wall():
    # the place point inside a U of 3 cm walls: every route must go round the U's end (x > 0.80)
    cell = load_cell("configs/zoo/u_detour.yaml")
    move = cell.moves[0]
    routes = distinct_routes(move.start, move.end, cell.bounds, move.keepouts, np.random.default_rng(4))
    assert routes
    for r in routes:
        assert _clear(r.taut, move.keepouts) and _clear(r.snug, move.keepouts)
        assert r.taut[:, 0].max() > 0.80 and r.taut_length_m < r.length_m


def test_distinct_routes_are_clear_and_go_different_ways():
    routes = distinct_routes(*POSTS_MOVE, POSTS_BOUNDS, POSTS, np.random.default_rng(3))
    for r in routes:
        assert _clear(r.points, POSTS) and _clear(r.taut, POSTS)
        assert r.taut_length_m <= r.length_m + 1e-12
    for i, a in enumerate(routes):
        for b in routes[i + 1:]:  # somewhere at least 3 cm apart
            gap = max(min(np.linalg.norm(b.taut - p, axis=1).min() for p in np.linspace(q0, q1, 50))
                      for q0, q1 in zip(a.taut[:-1], a.taut[1:]))
            assert gap > 0.03


def test_a_box_across_the_line_is_passed_on_both_sides():
    # a tall thin wall across the line, longer to the left: both ways round are found, the right one first
    wall = KeepOuts((Shape("wall", ShapeKind.BOX, (0.29, -0.15, -0.1, 0.31, 0.25, 1.1), 0.01, Role.OBSTACLE),))
    bounds = np.array([[-0.5, 1.0], [-0.5, 0.5], [0.0, 0.8]])
    routes = distinct_routes(np.array([0.0, 0.0, 0.4]), np.array([0.6, 0.0, 0.4]), bounds, wall,
                             np.random.default_rng(2))
    sides = [np.sign(r.taut[np.argmin(np.abs(r.taut[:, 0] - 0.3)), 1]) for r in routes]
    assert sides[0] < 0 and 1.0 in sides
