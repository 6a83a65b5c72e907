"""Cusps and corners: where |C'| vanishes and the tangent jumps (a reversal, or a corner from repeated
control points). No speed through one is safe but zero, so a profile stops there: the path is split and
each piece is timed from rest to rest.

A cusp is located where |C'|^2 is least, as the root of its derivative 2 C'.C'' (a simple root, found to
the last bit), not as the minimum of |C'|^2 itself: a minimiser of a quadratic bowl is only good to the
square root of the machine epsilon, about 1e-8 in u, and a split that far off leaves a reversing sliver
whose timing crawls. How well a cusp is found must not depend on where the path lies: rounding off the
origin makes |C'| at a reversal a tiny noise vector instead of exact zero, which the root does not mind."""
from dataclasses import dataclass

import numpy as np

from cobotplan.path.bspline import BSpline, span_grid

CELLS_PER_SPAN = 64
# the tangent turns by more than 45 degrees between two neighbouring samples (1/64 of a knot span):
# a radius that small is a corner, and a stop there costs next to nothing against slowing for it
CORNER_COS = np.cos(np.pi / 4)
# pieces shorter than this are rounding, not motion: no robot resolves a nanometre, and timing a
# sliver that reverses within it would crawl (a cusp this close to an end is the end's own rest)
MIN_PIECE_M = 1e-9
SAME_U = 1e-12     # cusps (or a cusp and an end) this close in u are one: a split needs room for its knots


def _slope(path: BSpline, u: float) -> float:
    """d|C'|^2/du / 2 = C'.C'' at u."""
    return float(np.dot(path.evaluate(u, 1), path.evaluate(u, 2)))


def _slowest(path: BSpline, lo: float, hi: float) -> float:
    """Where |C'| is least on [lo, hi]: the root of C'.C'' where it changes sign, else the slower end."""
    from scipy.optimize import brentq

    g_lo, g_hi = _slope(path, lo), _slope(path, hi)
    if g_lo >= 0.0 or g_hi <= 0.0:  # |C'| grows from lo, or shrinks up to hi (C'' may jump at a knot)
        speeds = np.linalg.norm(path.evaluate(np.array([lo, hi]), 1), axis=1)
        return lo if speeds[0] <= speeds[1] else hi
    return float(brentq(lambda x: _slope(path, x), lo, hi, xtol=1e-300, rtol=4.0 * np.finfo(float).eps,
                        maxiter=200))


def cusp_parameters(path: BSpline, cells_per_span: int = CELLS_PER_SPAN) -> np.ndarray:
    """Parameters u in (0, 1) of the path's cusps, sorted (slivers included: split_at_cusps drops them)."""
    u = span_grid(path.knots, path.order, cells_per_span)
    d = np.atleast_2d(path.evaluate(u, 1))
    speed = np.linalg.norm(d, axis=1)
    tangent = d / np.maximum(speed, 1e-300)[:, None]  # a zero-speed sample has no tangent: its pairs turn
    turn = np.einsum("ij,ij->i", tangent[:-1], tangent[1:])
    found = np.unique([_slowest(path, float(u[i]), float(u[i + 1])) for i in np.flatnonzero(turn < CORNER_COS)])
    found = found[(found > SAME_U) & (found < 1.0 - SAME_U)]
    if found.size > 1:  # one reversal seen from the two sample pairs beside it
        found = found[np.concatenate([[True], np.diff(found) > SAME_U])]
    return found


@dataclass(frozen=True)
class Pieces:
    """A path cut at its cusps. Consecutive pieces share their end points; a piece ends with C' = 0
    wherever its cusp is a true one (rounding left a nanometre-sized remainder)."""
    pieces: tuple[BSpline, ...]
    breaks: np.ndarray   # the whole path's u where each piece but the last ends (the cusps kept)


def _rejoined(piece: BSpline, start: np.ndarray, end: np.ndarray) -> BSpline:
    """The piece moved onto the given end points, with C' = 0 at an end wherever that moves it by no
    more than MIN_PIECE_M: a reversal that rounding left as a tiny sideways C' makes curvature blow up."""
    ctrl = piece.ctrl.copy()
    ctrl[0], ctrl[-1] = start, end
    for at, nxt in ((0, 1), (-1, -2)):
        if np.linalg.norm(ctrl[nxt] - ctrl[at]) <= MIN_PIECE_M:
            ctrl[nxt] = ctrl[at]
    return BSpline(ctrl, piece.order, piece.knots)


def split_at_cusps(path: BSpline, cusps: np.ndarray | None = None) -> Pieces:
    """The path's pieces between its cusps (found here unless given; the path itself when it has none).

    A piece shorter than MIN_PIECE_M (a reversal within rounding of another or of an end) is dropped,
    and the next piece starts where the last kept one ended: the path moves by less than MIN_PIECE_M."""
    cuts = cusp_parameters(path) if cusps is None else np.asarray(cusps, dtype=float)
    raw, rest, done = [], path, 0.0
    for c in cuts:
        left, rest = rest.split((c - done) / (1.0 - done))
        raw.append(left)
        done = c
    raw.append(rest)
    edges = np.concatenate([[0.0], cuts, [1.0]])
    kept, starts = [], []
    for k, piece in enumerate(raw):
        if piece.length >= MIN_PIECE_M:
            kept.append(piece)
            starts.append(edges[k])
    if len(raw) == 1 or not kept:
        return Pieces((path,), np.empty(0))
    ends = [path.start] + [p.ctrl[-1] for p in kept[:-1]] + [path.end]
    pieces = tuple(_rejoined(p, ends[k], ends[k + 1]) for k, p in enumerate(kept))
    return Pieces(pieces, np.asarray(starts[1:], dtype=float))
