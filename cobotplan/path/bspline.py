"""Clamped B-spline paths of any order."""
from functools import cached_property

import numpy as np

from cobotplan.path._kernels import clamped_uniform_knots, eval_many
from cobotplan.path.quadrature import gauss_legendre

_GL_X, _GL_W = gauss_legendre(8)  # per piece of the adaptive arc length


class PathError(ValueError):
    """A path that cannot be built or followed."""


class BSpline:
    """C(u) = sum_i N_{i,k}(u) P_i on u in [0, 1] with clamped knots.

    order k is the B-spline order (degree k - 1); cubic is order 4.
    """

    def __init__(self, ctrl, order: int = 4, knots=None):
        ctrl = np.ascontiguousarray(np.asarray(ctrl, dtype=float))
        if ctrl.ndim != 2 or ctrl.shape[1] != 3:
            raise PathError(f"control points must have shape (n, 3), got {ctrl.shape}")
        if order < 2:
            raise PathError(f"order must be >= 2, got {order}")
        if ctrl.shape[0] < order:
            raise PathError(f"need at least order={order} control points, got {ctrl.shape[0]}")
        if not np.all(np.isfinite(ctrl)):
            raise PathError("control points contain NaN or inf")
        if knots is None:
            knots = clamped_uniform_knots(ctrl.shape[0], order)
        knots = np.ascontiguousarray(np.asarray(knots, dtype=float))
        if knots.shape != (ctrl.shape[0] + order,) or np.any(np.diff(knots) < 0):
            raise PathError("knots must be non-decreasing with n_ctrl + order entries")
        if knots[0] != 0.0 or knots[-1] != 1.0:
            knots = (knots - knots[0]) / (knots[-1] - knots[0])
        self.ctrl = ctrl
        self.order = int(order)
        self.knots = knots

    # -- the Path interface -------------------------------------------------
    def evaluate(self, u, order: int = 0) -> np.ndarray:
        u_arr = np.ascontiguousarray(np.atleast_1d(np.asarray(u, dtype=float)))
        out = eval_many(self.knots, self.order, self.ctrl, u_arr, int(order))
        return out[0] if np.ndim(u) == 0 else out

    # -- geometry ----------------------------------------------------------
    @property
    def start(self) -> np.ndarray:
        return self.ctrl[0].copy()

    @property
    def end(self) -> np.ndarray:
        return self.ctrl[-1].copy()

    def curvature(self, u) -> np.ndarray:
        d1 = np.atleast_2d(self.evaluate(u, 1))
        d2 = np.atleast_2d(self.evaluate(u, 2))
        speed = np.linalg.norm(d1, axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            k = np.linalg.norm(np.cross(d1, d2), axis=1) / speed**3
        k = np.where(speed > 0, k, np.inf)
        return k[0] if np.ndim(u) == 0 else k

    def _speed_integral(self, a: np.ndarray, b: np.ndarray, rtol: float = 1e-14) -> np.ndarray:
        """Integral of |C'| over each [a_i, b_i]: 8-point Gauss-Legendre, halving pieces until two
        levels agree (near-cusps, where |C'| almost vanishes, need many levels)."""
        a, b = np.asarray(a, dtype=float).ravel(), np.asarray(b, dtype=float).ravel()
        total = np.zeros(a.size)

        def gl(lo, hi):
            h = hi - lo
            nodes = (lo[:, None] + h[:, None] * _GL_X[None, :]).ravel()
            sp = np.linalg.norm(self.evaluate(nodes, 1), axis=1).reshape(lo.size, -1)
            return (sp * _GL_W).sum(axis=1) * h

        owner, lo, hi = np.arange(a.size), a, b
        whole = gl(lo, hi)
        scale = max(float(np.abs(whole).sum()), 1e-300)
        # |C'| is known to rounding of the control points only: on a sliver (a piece next to a cusp, far
        # from the origin) that noise is all there is, and no number of halvings would meet rtol
        noise = 64.0 * np.finfo(float).eps * float(np.abs(self.ctrl).max()) * (self.order - 1)
        for depth in range(40):
            mid = 0.5 * (lo + hi)
            left, right = gl(lo, mid), gl(mid, hi)
            err = np.abs(left + right - whole)
            done = (err <= rtol * scale) | (err <= noise * (hi - lo) / self._span_at(mid)) | (depth == 39)
            np.add.at(total, owner[done], (left + right)[done])
            keep = ~done
            if not keep.any():
                break
            owner = np.concatenate([owner[keep], owner[keep]])
            lo, hi = np.concatenate([lo[keep], mid[keep]]), np.concatenate([mid[keep], hi[keep]])
            whole = np.concatenate([left[keep], right[keep]])
        return total

    def _span_at(self, u: np.ndarray) -> np.ndarray:
        """The width of the knot span holding each u (C' there is a difference of control points over it)."""
        k = np.clip(np.searchsorted(self.knots, u, side="right"), self.order, self.knots.size - self.order)
        return self.knots[k] - self.knots[k - 1]

    @cached_property
    def _arc_table(self) -> tuple[np.ndarray, np.ndarray]:
        """Arc length at the grid of 32 cells per knot span (adaptive Gauss-Legendre per cell)."""
        u = span_grid(self.knots, self.order, 32)
        s = np.concatenate([[0.0], np.cumsum(self._speed_integral(u[:-1], u[1:]))])
        return u, s

    @property
    def length(self) -> float:
        return float(self._arc_table[1][-1])

    def arc_length(self, u) -> np.ndarray:
        """s(u), accurate to about 1e-12 relative (adaptive Gauss-Legendre from the nearest table node)."""
        grid, s_tab = self._arc_table
        u_arr = np.clip(np.atleast_1d(np.asarray(u, dtype=float)), 0.0, 1.0)
        k = np.clip(np.searchsorted(grid, u_arr, side="right") - 1, 0, grid.size - 2)
        s = s_tab[k] + self._speed_integral(grid[k], u_arr)
        return s[0] if np.ndim(u) == 0 else s

    def parameter_at(self, s) -> np.ndarray:
        """u(s), the inverse of arc_length: Newton steps inside the bracket of the table, bisecting where
        a step would leave it (near a cusp |C'| vanishes and plain Newton crawls)."""
        grid, s_tab = self._arc_table
        s_arr = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, s_tab[-1])
        k = np.clip(np.searchsorted(s_tab, s_arr, side="right") - 1, 0, grid.size - 2)
        lo, hi = grid[k].copy(), grid[k + 1].copy()
        u = np.clip(np.interp(s_arr, s_tab, grid), lo, hi)
        tol = 1e-15 * max(float(s_tab[-1]), 1e-300)
        active = np.arange(u.size)
        for _ in range(100):
            err = self.arc_length(u[active]) - s_arr[active]
            done = np.abs(err) <= tol
            above = err > 0
            hi[active[above]] = u[active[above]]
            lo[active[~above]] = u[active[~above]]
            speed = np.linalg.norm(np.atleast_2d(self.evaluate(u[active], 1)), axis=1)
            step = u[active] - err / np.maximum(speed, 1e-300)
            a, b = lo[active], hi[active]
            inside = (step > a) & (step < b)
            nxt = np.where(inside, step, 0.5 * (a + b))
            keep = ~done & (b - a > 0)
            u[active[keep]] = nxt[keep]
            active = active[keep]
            if active.size == 0:
                break
        return u[0] if np.ndim(s) == 0 else u

    # -- exact refinement ----------------------------------------------------
    def insert_knot(self, u: float, times: int = 1) -> "BSpline":
        """The same curve with knot u inserted `times` times (Boehm): more control points, no change."""
        p = self.order - 1
        knots, ctrl = self.knots.copy(), self.ctrl.copy()
        for _ in range(times):
            k = int(np.clip(np.searchsorted(knots, u, side="right") - 1, p, knots.size - self.order - 1))
            new = np.empty((ctrl.shape[0] + 1, 3))
            new[: k - p + 1] = ctrl[: k - p + 1]
            new[k + 1 :] = ctrl[k:]
            for i in range(k - p + 1, k + 1):
                span = knots[i + p] - knots[i]
                alpha = (u - knots[i]) / span if span > 0 else 0.0
                new[i] = (1 - alpha) * ctrl[i - 1] + alpha * ctrl[i]
            knots, ctrl = np.insert(knots, k + 1, u), new
        return BSpline(ctrl, self.order, knots)

    def split(self, u: float) -> tuple["BSpline", "BSpline"]:
        """The pieces on [0, u] and [u, 1], each re-parameterised on [0, 1]."""
        if not 0.0 < u < 1.0:
            raise PathError(f"split parameter must lie inside (0, 1), got {u}")
        p = self.order - 1
        have = int(np.sum(np.abs(self.knots - u) <= 1e-15))
        full = self.insert_knot(u, max(p - have, 0)) if have < p else self
        m = int(np.argmax(np.abs(full.knots - u) <= 1e-15))  # first copy of u
        at = full.ctrl[m - 1]
        left = BSpline(full.ctrl[:m], self.order, np.concatenate([full.knots[:m], np.full(p + 1, u)]))
        right = BSpline(full.ctrl[m - 1 :], self.order, np.concatenate([np.full(p + 1, u), full.knots[m + p :]]))
        left.ctrl[-1] = right.ctrl[0] = at
        return left, right

    # -- constructors --------------------------------------------------------
    @classmethod
    def line(cls, start, end) -> "BSpline":
        """The straight segment as an order-2 B-spline."""
        return cls(np.vstack([start, end]), order=2)

    @classmethod
    def through(cls, points, order: int = 4) -> "BSpline":
        """The interpolating B-spline through waypoints (scipy's not-a-knot conditions)."""
        from scipy.interpolate import make_interp_spline

        points = np.asarray(points, dtype=float)
        if points.ndim != 2 or points.shape[1] != 3:
            raise PathError(f"waypoints must have shape (n, 3), got {points.shape}")
        if points.shape[0] < 2:
            raise PathError("need at least 2 waypoints")
        chord = np.linalg.norm(np.diff(points, axis=0), axis=1)
        if np.any(chord <= 0):
            raise PathError("consecutive waypoints coincide")
        k = min(order - 1, points.shape[0] - 1)
        u = np.concatenate([[0.0], np.cumsum(chord)]) / chord.sum()
        spl = make_interp_spline(u, points, k=k)
        return cls(spl.c, order=k + 1, knots=spl.t)


def span_grid(knots: np.ndarray, order: int, cells_per_span: int) -> np.ndarray:
    """Parameters splitting every non-empty knot span into equal cells (knots included)."""
    distinct = np.unique(knots[order - 1 : knots.size - order + 1])
    parts = [np.linspace(a, b, cells_per_span + 1)[:-1] for a, b in zip(distinct[:-1], distinct[1:])]
    return np.concatenate(parts + [distinct[-1:]])

