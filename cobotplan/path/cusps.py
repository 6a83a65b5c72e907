"""Cusps and corners: where |C'| vanishes and the tangent jumps (a reversal, or a corner from repeated
control points). No speed through one is safe but zero, so a profile stops there: the path is split and
each piece is timed from rest to rest."""
import numpy as np

from cobotplan.path.bspline import BSpline, span_grid

CELLS_PER_SPAN = 64
# the tangent turns by more than 45 degrees between two neighbouring samples (1/64 of a knot span):
# a radius that small is a corner, and a stop there costs next to nothing against slowing for it
CORNER_COS = np.cos(np.pi / 4)
END_GAP_U = 1e-9   # a cusp this close to an end is the end's own rest


def cusp_parameters(path: BSpline, cells_per_span: int = CELLS_PER_SPAN) -> np.ndarray:
    """Parameters u in (0, 1) of the path's cusps, sorted."""
    from scipy.optimize import minimize_scalar

    u = span_grid(path.knots, path.order, cells_per_span)
    d = np.atleast_2d(path.evaluate(u, 1))
    speed = np.linalg.norm(d, axis=1)
    tangent = d / np.maximum(speed, 1e-300)[:, None]
    turn = np.einsum("ij,ij->i", tangent[:-1], tangent[1:])
    found = [float(u[i]) for i in np.flatnonzero(speed[1:-1] == 0.0) + 1]
    for i in np.flatnonzero(turn < CORNER_COS):
        res = minimize_scalar(lambda x: float(np.sum(path.evaluate(x, 1) ** 2)), bounds=(u[i], u[i + 1]),
                              method="bounded", options={"xatol": 1e-14})
        found.append(float(res.x))
    found = np.unique(np.asarray(found, dtype=float))
    found = found[(found > END_GAP_U) & (found < 1.0 - END_GAP_U)]
    if found.size > 1:  # one reversal seen from two sample pairs
        found = found[np.concatenate([[True], np.diff(found) > 1e-9])]
    return found


def split_at_cusps(path: BSpline, cusps: np.ndarray | None = None) -> list[BSpline]:
    """The path's pieces between its cusps (found here unless given; the path itself when it has none)."""
    pieces, rest, done = [], path, 0.0
    for c in cusp_parameters(path) if cusps is None else cusps:
        local = (c - done) / (1.0 - done)
        left, rest = rest.split(local)
        pieces.append(left)
        done = c
    return pieces + [rest]
