"""Signed distances against closed forms, and the violation that the search's Deb rules compare."""
import numpy as np
import pytest

from cobotplan.geometry.shapes import KeepOuts, Role, Shape, ShapeKind

SPHERE = Shape("s", ShapeKind.SPHERE, (0.0, 0.0, 0.0, 0.5), 0.0, Role.OBSTACLE)
BOX = Shape("b", ShapeKind.BOX, (0.0, 0.0, 0.0, 1.0, 2.0, 3.0), 0.0, Role.OBSTACLE)
CYLINDER = Shape("c", ShapeKind.CYLINDER, (0.0, 0.0, 0.5, 0.0, 1.0), 0.0, Role.OBSTACLE)
REACH = Shape("r", ShapeKind.REACH, (0.0, 0.0, 0.0, 1.0), 0.0, Role.ROBOT)


@pytest.mark.parametrize("shape, point, expected", [
    (SPHERE, (1.0, 0.0, 0.0), 0.5), (SPHERE, (0.0, 0.0, 0.0), -0.5),
    (BOX, (2.0, 1.0, 1.0), 1.0), (BOX, (0.5, 1.0, 1.5), -0.5), (BOX, (2.0, 3.0, 1.0), np.sqrt(2.0)),
    (CYLINDER, (1.5, 0.0, 0.5), 1.0), (CYLINDER, (0.0, 0.0, 2.0), 1.0), (CYLINDER, (0.0, 0.0, 0.5), -0.5),
    (REACH, (0.5, 0.0, 0.0), 0.5), (REACH, (2.0, 0.0, 0.0), -1.0),
])
def test_signed_distance_matches_the_closed_form(shape, point, expected):
    assert shape.signed_distance(np.array([point]))[0] == pytest.approx(expected, abs=1e-12)


def test_violation_is_zero_exactly_when_every_margin_is_kept():
    keep = KeepOuts((Shape("s", ShapeKind.SPHERE, (0.0, 0.0, 0.0, 0.5), 0.1, Role.OBSTACLE),))
    clear = np.array([[0.7, 0.0, 0.0], [0.0, 0.61, 0.0]])
    assert keep.violation(clear) == 0.0
    close = np.array([[0.55, 0.0, 0.0]])  # outside the sphere, inside its margin
    assert keep.violation(close) > 0.0
    assert keep.violation(np.array([[0.0, 0.0, 0.0]])) > keep.violation(close)  # deeper is worse
    assert keep.min_distances(clear)[0] == pytest.approx(0.11)  # the nearer point, 0.61 - 0.5


@pytest.mark.parametrize("kind, params", [(ShapeKind.BOX, (0.0, 0.0, 0.0, 0.2, 0.2, 0.2)),
                                          (ShapeKind.CYLINDER, (0.1, 0.1, 0.1, 0.0, 0.2)),
                                          (ShapeKind.SPHERE, (0.1, 0.1, 0.1, 0.1))])
def test_a_point_inside_a_shape_with_zero_margin_is_a_violation(kind, params):
    """The culling test once skipped shapes with margin 0 (gap 0 < 0 is false), so an axis keep-out
    never constrained the search or RRT*."""
    keep = KeepOuts((Shape("s", kind, params, 0.0, Role.ROBOT),))
    assert keep.violation(np.array([[0.1, 0.1, 0.1]])) > 0
    assert keep.violation(np.array([[0.1, 0.1, 0.1], [0.15, 0.1, 0.1]])) > 0
