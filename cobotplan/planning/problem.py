"""One move as an optimisation problem: x = the inner control points (3 per point)."""
from functools import cached_property

import numpy as np

from cobotplan.model.cell import Move
from cobotplan.optimize.problem import Audit, Evaluation
from cobotplan.path._kernels import clamped_uniform_knots, eval_grid, grid_basis
from cobotplan.path.bspline import BSpline
from cobotplan.planning._objective import evaluate_batch
from cobotplan.profile.profiler import PathGrid
from cobotplan.profile.types import ProfilerSettings

AUDIT_CHECK_FACTOR = 8   # the audit samples the path this many times as densely as the check points
AUDIT_DEPTH_M = 0.005    # a path deeper than this in a margin between check points slips through a shape:
                         # a local repair (steps of a few mm) cannot pull it out, so the search is stopped


class MoveProblem:
    """minimise T(x) subject to V(x) = 0, x within the bounds (Algorithm 1 with Deb's rules)."""

    def __init__(self, move: Move, n_ctrl: int, order: int, bounds: np.ndarray, check_points: int,
                 settings: ProfilerSettings = ProfilerSettings().compiled_only, conservative: bool = False,
                 knots: np.ndarray | None = None, margin_pad_m: float = 0.0):
        self.move = move
        self.n_ctrl, self.order = n_ctrl, order
        self.dim = 3 * (n_ctrl - 2)
        self.lower = np.tile(bounds[:, 0], n_ctrl - 2)
        self.upper = np.tile(bounds[:, 1], n_ctrl - 2)
        self.check_points = check_points
        knots = clamped_uniform_knots(n_ctrl, order) if knots is None else np.ascontiguousarray(knots, dtype=float)
        self.grid = PathGrid(knots, order, n_ctrl, settings)
        u_check = np.linspace(0.0, 1.0, check_points)
        self.c_spans, self.c_basis = grid_basis(knots, order, n_ctrl, u_check, 0)
        self.limits_array = move.limits.as_array()
        self.conservative = conservative  # inflate margins by half the largest check-point gap
        self.margin_pad_m = margin_pad_m  # added to every margin [m]

    def densified(self, check_points: int) -> "MoveProblem":
        """The same problem with more check points and the conservative (Lipschitz) clearance test."""
        return MoveProblem(self.move, self.n_ctrl, self.order, self.bounds, check_points, self.grid.settings,
                           conservative=True, knots=self.grid.knots, margin_pad_m=self.margin_pad_m)

    def padded(self, check_points: int, margin_pad_m: float) -> "MoveProblem":
        """The same problem with more check points and every margin grown by margin_pad_m, not inflated:
        for a local search from a verified path, which sits on its margins (the conservative test would
        make it infeasible by half a check-point gap), the pad covering what dense points miss."""
        return MoveProblem(self.move, self.n_ctrl, self.order, self.bounds, check_points, self.grid.settings,
                           knots=self.grid.knots, margin_pad_m=margin_pad_m)

    @property
    def bounds(self) -> np.ndarray:
        return np.column_stack([self.lower[:3], self.upper[:3]])

    def refined(self, n_ctrl: int, x: np.ndarray) -> tuple["MoveProblem", np.ndarray]:
        """The problem with n_ctrl control points (knots inserted at the middle of the widest spans) and the
        point x of this problem in it: the same curve exactly, so a search there starts where this one ended."""
        path = self.path(x)
        for _ in range(n_ctrl - self.n_ctrl):
            inner = np.unique(path.knots)
            k = int(np.argmax(np.diff(inner)))
            path = path.insert_knot(0.5 * (inner[k] + inner[k + 1]))
        finer = MoveProblem(self.move, n_ctrl, self.order, self.bounds, self.check_points, self.grid.settings,
                            self.conservative, knots=path.knots, margin_pad_m=self.margin_pad_m)
        return finer, np.clip(path.ctrl[1:-1].ravel(), finer.lower, finer.upper)

    def control_points(self, x: np.ndarray) -> np.ndarray:
        return np.vstack([self.move.start, np.asarray(x).reshape(-1, 3), self.move.end])

    def path(self, x: np.ndarray) -> BSpline:
        return BSpline(self.control_points(x), self.order, self.grid.knots)

    def evaluate(self, X: np.ndarray) -> Evaluation:
        X = np.ascontiguousarray(np.atleast_2d(X), dtype=float)
        ko = self.move.keepouts
        margins = ko.margins + self.margin_pad_m if self.margin_pad_m else ko.margins
        e = evaluate_batch(X, self.move.start, self.move.end, self.c_spans, self.c_basis, ko.kinds, ko.params,
                              ko.grid, margins, self.conservative, *self.grid.kernel_args, self.limits_array,
                              self.grid.settings.kernel_tuple)
        return Evaluation(e.times, e.violations)

    @cached_property
    def _audit_basis(self) -> tuple[np.ndarray, np.ndarray]:
        """The audit's sample grid: built on the first audit, since the local stages' problems never run one."""
        u_audit = np.linspace(0.0, 1.0, AUDIT_CHECK_FACTOR * self.check_points)
        return grid_basis(self.grid.knots, self.order, self.n_ctrl, u_audit, 0)

    def depth_between_checks(self, x: np.ndarray) -> float:
        """How deep the path of x goes into a margin at AUDIT_CHECK_FACTOR times the check points [m] (0: clear)."""
        spans, basis = self._audit_basis
        pts = np.empty((spans.shape[0], 1, 3))
        eval_grid(np.ascontiguousarray(self.control_points(x)), spans, basis, pts)
        clearance = self.move.keepouts.clearance(pts[:, 0, :]) - self.margin_pad_m
        return max(0.0, -float(clearance.min()))

    def audit(self) -> Audit:
        """The search's check on its best: no deeper than AUDIT_DEPTH_M in a margin between the check points."""
        return Audit(lambda x: self.depth_between_checks(x) <= AUDIT_DEPTH_M)

    # -- seeds ---------------------------------------------------------------
    def straight_seed(self) -> np.ndarray:
        return np.linspace(self.move.start, self.move.end, self.n_ctrl)[1:-1].ravel()

    def straight_time(self) -> float:
        """The straight line's time [s], obstacles ignored: a lower bound on T(x) for every x."""
        return float(self.grid.time(self.control_points(self.straight_seed()), self.limits_array).duration)

    def straight_time_of_length(self, length_m: float) -> float:
        """The time [s] of a straight move of this length under the move's limits."""
        ctrl = np.linspace([0.0, 0.0, 0.0], [length_m, 0.0, 0.0], self.n_ctrl)
        return float(self.grid.time(np.ascontiguousarray(ctrl), self.limits_array).duration)

    def route_seed(self, route: np.ndarray) -> np.ndarray:
        """Least-squares fit of the control points to a polyline route (ends fixed)."""
        seg = np.linalg.norm(np.diff(route, axis=0), axis=1)
        s = np.concatenate([[0.0], np.cumsum(seg)])
        u = np.linspace(0, 1, 400)
        pts = np.column_stack([np.interp(u * s[-1], s, route[:, k]) for k in range(3)])
        spans, basis = grid_basis(self.grid.knots, self.order, self.n_ctrl, u, 0)
        A = np.zeros((u.size, self.n_ctrl))
        for i in range(u.size):
            A[i, spans[i] - self.order + 1 : spans[i] + 1] = basis[i, 0]
        rhs = pts - np.outer(A[:, 0], route[0]) - np.outer(A[:, -1], route[-1])
        inner, *_ = np.linalg.lstsq(A[:, 1:-1], rhs, rcond=None)
        return np.clip(inner.ravel(), self.lower, self.upper)
