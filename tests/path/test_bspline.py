import numpy as np
import pytest
from scipy.integrate import quad
from scipy.interpolate import BSpline as ScipyBSpline

from cobotplan.path.bspline import BSpline, PathError


@pytest.mark.parametrize("order", [2, 3, 4, 5])
@pytest.mark.parametrize("n_ctrl_extra", [0, 1, 4, 8])
def test_derivatives_match_scipy(rng, order, n_ctrl_extra):
    ctrl = rng.normal(size=(order + n_ctrl_extra, 3))
    path = BSpline(ctrl, order)
    ref = ScipyBSpline(path.knots, ctrl, order - 1)
    u = np.concatenate([rng.uniform(0, 1, 200), [0.0, 1.0]])
    for k in range(4):
        np.testing.assert_allclose(path.evaluate(u, k), ref(u, nu=k), atol=1e-9 * (1 + np.abs(ref(u, nu=k)).max()))


def test_arc_length_and_inverse(rng):
    ctrl = rng.uniform(-0.5, 0.5, size=(8, 3))
    path = BSpline(ctrl)
    speed = lambda u: np.linalg.norm(path.evaluate(u, 1))
    for u in (0.13, 0.5, 0.77, 1.0):
        ref, _ = quad(speed, 0, u, epsabs=1e-14, epsrel=1e-13, limit=200)
        assert abs(path.arc_length(u) - ref) <= 1e-9 * ref
    s = np.linspace(0, path.length, 17)
    np.testing.assert_allclose(path.arc_length(path.parameter_at(s)), s, atol=1e-11)


def test_curvature_of_a_circle_arc():
    # an interpolating cubic through points of a circle of radius 0.3 approximates curvature 1/0.3
    th = np.linspace(0, np.pi / 2, 30)
    pts = np.column_stack([0.3 * np.cos(th), 0.3 * np.sin(th), np.zeros_like(th)])
    path = BSpline.through(pts)
    k = path.curvature(np.linspace(0.2, 0.8, 9))
    np.testing.assert_allclose(k, 1 / 0.3, rtol=1e-3)


def test_interpolating_spline_passes_through_points(rng):
    pts = rng.uniform(-1, 1, size=(6, 3))
    path = BSpline.through(pts)
    d = [np.min(np.linalg.norm(path.evaluate(np.linspace(0, 1, 20001)) - p, axis=1)) for p in pts]
    assert max(d) < 1e-4
    np.testing.assert_allclose(path.start, pts[0])
    np.testing.assert_allclose(path.end, pts[-1])


@pytest.mark.parametrize(
    "ctrl, order",
    [(np.zeros((3, 3)), 4), (np.array([[0, 0, np.nan]] * 4), 4), (np.zeros((4, 2)), 4), (np.zeros((4, 3)), 1)],
)
def test_bad_paths_are_refused(ctrl, order):
    with pytest.raises(PathError):
        BSpline(ctrl, order)


@pytest.mark.parametrize("order", [2, 3, 4, 5])
def test_knot_insertion_keeps_the_curve_and_split_gives_its_pieces(rng, order):
    path = BSpline(rng.uniform(-1, 1, (order + 4, 3)), order)
    u = np.linspace(0.0, 1.0, 257)
    for at in rng.uniform(0.01, 0.99, 3):
        finer = path.insert_knot(at, 2)
        assert finer.ctrl.shape[0] == path.ctrl.shape[0] + 2
        np.testing.assert_allclose(finer.evaluate(u), path.evaluate(u), atol=1e-13)
        left, right = path.split(at)
        np.testing.assert_allclose(left.evaluate(u), path.evaluate(u * at), atol=1e-13)
        np.testing.assert_allclose(right.evaluate(u), path.evaluate(at + u * (1 - at)), atol=1e-13)
        assert left.length + right.length == pytest.approx(path.length, rel=1e-12)


def test_cusps_are_found_where_the_path_reverses():
    from cobotplan.path.cusps import cusp_parameters, split_at_cusps

    back_and_forth = BSpline.through(np.array([[0, 0, 0], [0.2, 0, 0], [0, 0, 0], [0.2, 0, 0]], float))
    cusps = cusp_parameters(back_and_forth)
    assert cusps.size == 2
    for c in cusps:  # the tangent vanishes there
        assert np.linalg.norm(back_and_forth.evaluate(c, 1)) < 1e-6 * np.linalg.norm(back_and_forth.evaluate(0.5, 1))
    split = split_at_cusps(back_and_forth)
    assert len(split.pieces) == 3
    np.testing.assert_array_equal(split.breaks, cusps)
    smooth = BSpline(np.array([[0, 0, 0], [0.1, 0.1, 0], [0.3, 0.0, 0.1], [0.4, 0.2, 0.0]], float))
    assert cusp_parameters(smooth).size == 0


def test_a_reversal_off_the_origin_is_found_to_the_last_bit_and_its_pieces_end_at_rest():
    """Off the origin rounding leaves |C'| at a reversal a tiny sideways vector: the cusp must still be
    where C'.C'' changes sign, each piece must end with C' = 0, and nothing must be left between them."""
    from scipy.spatial.transform import Rotation

    from cobotplan.path.cusps import MIN_PIECE_M, split_at_cusps

    rng = np.random.default_rng(7)
    base = np.array([[0.0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.1, 0, 0], [0.0, 0, 0]])
    for _ in range(20):
        turn = Rotation.random(random_state=int(rng.integers(1 << 31))).as_matrix()
        path = BSpline.through(base @ turn.T + rng.uniform(-1.0, 1.0, 3))
        split = split_at_cusps(path)
        assert split.breaks.size == 1 and abs(split.breaks[0] - 0.5) < 1e-12, split.breaks
        left, right = split.pieces
        np.testing.assert_array_equal(left.ctrl[-1], right.ctrl[0])
        assert np.linalg.norm(left.evaluate(1.0, 1)) == 0.0 and np.linalg.norm(right.evaluate(0.0, 1)) == 0.0
        assert abs(left.length + right.length - path.length) < 2 * MIN_PIECE_M
        assert left.length == pytest.approx(0.2, abs=1e-9) and right.length == pytest.approx(0.2, abs=1e-9)
