"""The RRT* baseline's state validity agrees with the optimiser's clearance test and the bounds."""
import numpy as np

from cobotplan.baselines.rrt import RRTQuery, RRTSettings, state_validity
from cobotplan.geometry.shapes import KeepOuts, Role, Shape, ShapeKind

BOUNDS = np.array([[-0.5, 0.5], [-0.4, 0.4], [0.0, 0.6]])
SHAPES = KeepOuts((Shape("crate", ShapeKind.BOX, (0.0, -0.1, 0.0, 0.1, 0.1, 0.3), 0.02, Role.OBSTACLE),
                   Shape("lamp", ShapeKind.SPHERE, (-0.2, 0.2, 0.3, 0.05), 0.01, Role.OBSTACLE)))


def _validity():
    return state_validity(RRTQuery("M", np.zeros(3), np.ones(3), BOUNDS, SHAPES.kinds, SHAPES.params,
                                   SHAPES.grid, SHAPES.margins, RRTSettings(), seed=1))


def test_a_state_is_valid_exactly_where_the_optimisers_check_passes(rng):
    valid = _validity()
    points = rng.uniform(BOUNDS[:, 0], BOUNDS[:, 1], size=(4000, 3))
    expected = [SHAPES.violation(p[None, :]) == 0.0 for p in points]
    assert [valid(p) for p in points] == expected
    assert not all(expected) and any(expected)  # the sample meets both answers


def test_a_state_outside_the_bounds_is_invalid_on_every_axis():
    valid = _validity()
    inside = np.array([-0.4, 0.3, 0.5])
    for axis in range(3):
        for side, step in ((0, -1e-9), (1, 1e-9)):
            p = inside.copy()
            p[axis] = BOUNDS[axis, side]
            assert valid(p), (axis, side)      # on the bound: inside
            p[axis] += step
            assert not valid(p), (axis, side)  # just past it: outside
