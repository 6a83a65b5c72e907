"""The ride plan: the speed along the path that rides V_lim with jerk-limited transitions.

The critical-point and grid plans join S-curves at zero acceleration, so where V_lim keeps rising or
falling they step under it. This plan is the jerk-limited time-optimal parameterisation in arc length,
solved as a short sequence of linear programmes (HiGHS), in b = v^2 and a at nodes placed about evenly
in time:
  - b' = 2 a, with a linear in s per cell (b quadratic): one linear equation per cell;
  - |a| <= a_max and b <= V_lim^2 at the nodes, V_lim taken as the lower of each node's neighbouring
    samples (it is monotone between samples, so that bounds it over each cell);
  - the jerk is j = v a': |a'| <= j_max / sqrt(U) per cell, where U bounds b over the cell. U is a trust
    region around the last solution, so every programme's solution is jerk-feasible, and the region
    shrinks as the time stops improving (sequential linear programming on the convex time integral);
  - a cell that starts or ends at rest is crossed at one constant jerk (b = 1.5 h |a| at its far end).
The result's exact motion (profile/_ride.py) is checked cell by cell against every limit, and a
remaining excess (the solver's tolerance) is removed by one uniform slow-down, which only lowers v, a and j.
"""
import math
from dataclasses import dataclass

import numpy as np

from cobotplan.profile import _grid_plan as grid
from cobotplan.profile import _ride

REST_FRACTION = 1e-9      # a node capped below this fraction of v_max is at rest: the plan is not tried
GROWTH = 0.15             # the trust region's first relative growth of v per programme ...
GROWTH_FLOOR_FRACTION = 0.15  # ... plus this part of it times v_max (so a node near 0 can rise)
SHRINK = 0.6              # the growth shrinks by this factor when a programme gains under ...
STALL = 2e-3              # ... this fraction of the time
MAX_STALLS = 6            # the programmes stop after this many stalls
WEIGHT_FLOOR = 1e-4       # b below this fraction of v_max^2 weighs as this much in the time's gradient
SAFETY = 1.0 - 1e-9       # the uniform slow-down leaves this much room under each limit
LP_METHOD = "highs"
CELLS_PER_JERK_TIME = 12  # a long motion's cells: at least this many per a_max / j_max ...
MAX_CELL_FACTOR = 4       # ... up to this many times ProfilerSettings.ride_cells


@dataclass(frozen=True)
class RidePlan:
    """Nodes s [m] with speeds v [m/s] and accelerations a [m/s^2], and each cell's exact motion."""

    s: np.ndarray
    v: np.ndarray
    a: np.ndarray
    kinds: np.ndarray
    durations: np.ndarray
    qs: np.ndarray        # a' [1/s^2] per regular cell (the jerk is q v)
    jerks: np.ndarray     # the constant jerk [m/s^3] of a cell from or to rest
    entry_v: np.ndarray
    entry_a: np.ndarray
    duration: float
    slowdown: float       # the uniform factor applied after the check (1: none)

    def evaluate(self, times: np.ndarray) -> np.ndarray:
        return _ride.sample_cells(self.s, self.kinds, self.durations, self.qs, self.jerks, self.entry_v,
                                  self.entry_a, np.ascontiguousarray(times, dtype=float))


def ride_cell_count(duration_s: float, limits, cells: int) -> int:
    """cells, or more on a long motion: at least CELLS_PER_JERK_TIME cells per a_max / j_max (the time a
    change of acceleration takes), up to MAX_CELL_FACTOR times cells."""
    jerk_time = limits.a_max / limits.j_max
    wanted = duration_s * CELLS_PER_JERK_TIME / jerk_time if jerk_time > 0.0 else math.inf
    return int(min(max(cells, math.ceil(wanted)), MAX_CELL_FACTOR * cells))


def ride_nodes(knots, order, ctrl, lim, samples, v_estimate, cells: int, slow_floor: float):
    """Nodes (u, s, V_lim) about evenly in time by v_estimate(s) (floored at slow_floor * v_max): every
    critical point, end and sampled minimum of V_lim, the samples that start a new cell's time, and each
    cell split evenly in u where it is longer. A cell then holds no minimum of V_lim inside, so the lower
    of its ends bounds it (as between samples)."""
    m, nc = samples.u.size, samples.crit_s.size
    mu, ms, mv = np.empty(m + nc), np.empty(m + nc), np.empty(m + nc)
    is_crit = np.zeros(m + nc, dtype=np.bool_)
    nm = grid.merge_critical(samples.u, samples.s, samples.vlim, samples.crit_u, samples.crit_s, samples.crit_v,
                             nc, mu, ms, mv, is_crit)
    mu, ms, mv, is_crit = mu[:nm], ms[:nm], mv[:nm], is_crit[:nm]
    pace = np.maximum(v_estimate(0.5 * (ms[1:] + ms[:-1])), slow_floor * lim[0])
    elapsed = np.r_[0.0, np.cumsum(np.diff(ms) / pace)]
    cell_time = elapsed[-1] / cells
    bucket = np.floor(elapsed / cell_time)
    keep = is_crit.copy()
    keep[[0, -1]] = True
    # and every sample below both neighbours: a speed cap's kink (linear between its breakpoints) is a
    # minimum of V_lim that the critical points, minima of the curvature's limit, do not name
    keep[1:-1] |= (mv[1:-1] <= mv[:-2]) & (mv[1:-1] <= mv[2:])
    keep[1:] |= bucket[1:] != bucket[:-1]
    ku, ks, kv, kt = mu[keep], ms[keep], mv[keep], elapsed[keep]
    sub = np.append(np.maximum(np.ceil(np.diff(kt) / cell_time - 1e-9), 1).astype(np.int64), 1)
    total = int(sub[:-1].sum()) + 1
    ru, rs, rv = np.empty(total), np.empty(total), np.empty(total)
    n = grid.refine(knots, order, ctrl, lim, ku, ks, kv, ku.size, sub, ru, rs, rv)
    return ru[:n], rs[:n], rv[:n]


def _node_caps(vlim: np.ndarray, v_max: float) -> np.ndarray:
    caps = np.minimum(vlim, v_max)
    caps[1:-1] = np.minimum(caps[1:-1], np.minimum(caps[:-2], caps[2:]))
    caps[0] = caps[-1] = 0.0
    return caps


class _Programme:
    """The linear programme's fixed parts, in scaled units (s by the length, v by v_max, a by a_max), so
    that HiGHS's absolute tolerances are relative ones."""

    def __init__(self, s, caps, v_max, a_max, j_max):
        from scipy import sparse

        n = s.size
        self.n, self.length = n, s[-1]
        self.v_max, self.a_max, self.j_max = v_max, a_max, j_max
        self.h = np.diff(s) / self.length
        self.kinds = np.full(n - 1, _ride.REGULAR, dtype=np.int64)
        self.kinds[0], self.kinds[-1] = _ride.LAUNCH, _ride.LAND
        self.cap2 = (caps / v_max) ** 2
        # b' = 2 a in real units: d(b v_max^2) / d(s L) = 2 a a_max  ->  db / ds = 2 alpha a, alpha below
        self.alpha = a_max * self.length / v_max ** 2
        reg = np.arange(1, n - 2)
        self.reg = reg
        h = self.h
        rows = [np.repeat(np.arange(reg.size), 4), [reg.size] * 2, [reg.size + 1] * 2]
        cols = [np.column_stack([reg + 1, reg, n + reg, n + reg + 1]).ravel(), [1, n + 1], [n - 2, 2 * n - 2]]
        vals = [np.column_stack([np.ones(reg.size), -np.ones(reg.size), -self.alpha * h[reg],
                                 -self.alpha * h[reg]]).ravel(),
                [1.0, -1.5 * self.alpha * h[0]], [1.0, 1.5 * self.alpha * h[-1]]]
        self.a_eq = sparse.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                                      shape=(reg.size + 2, 2 * n))
        r = np.arange(reg.size)
        diff = sparse.csr_matrix((np.r_[np.ones(reg.size), -np.ones(reg.size)], (np.r_[r, r], np.r_[n + reg + 1, n + reg])),
                                 shape=(reg.size, 2 * n))
        self.a_ub = sparse.vstack([diff, -diff]).tocsr()
        self.a_lo, self.a_hi = np.full(n, -1.0), np.full(n, 1.0)
        self.a_lo[[0, -1]] = self.a_hi[[0, -1]] = 0.0
        launch = (6.0 * h[[0, -1]] * self.length) ** (1 / 3) * j_max ** (2 / 3) / a_max  # constant jerk j_max
        self.a_lo[1], self.a_hi[1] = 0.0, min(1.0, launch[0])
        self.a_lo[-2], self.a_hi[-2] = -min(1.0, launch[1]), 0.0
        self.node_weight = np.r_[h, 0.0] + np.r_[0.0, h]

    def solve(self, trust2, b_at):
        """b, a (real units) maximising the time's linearisation at b_at within b <= trust2 (scaled)."""
        from scipy.optimize import linprog

        n, reg = self.n, self.reg
        bound = np.maximum(trust2[reg], trust2[reg + 1])
        # |a' real| = |da| a_max / (h L) <= j_max / (v_max sqrt(U))
        da = self.h[reg] * self.length * self.j_max / (self.a_max * self.v_max * np.sqrt(np.maximum(bound, 1e-300)))
        weight = self.node_weight * np.maximum(b_at, WEIGHT_FLOOR) ** -1.5
        cost = np.r_[-weight / weight.max(), np.zeros(n)]
        upper = trust2.copy()
        upper[[0, -1]] = 0.0
        bounds = np.column_stack([np.r_[np.zeros(n), self.a_lo], np.r_[upper, self.a_hi]])
        res = linprog(cost, A_ub=self.a_ub, b_ub=np.r_[da, da], A_eq=self.a_eq, b_eq=np.zeros(self.a_eq.shape[0]),
                      bounds=bounds, method=LP_METHOD,
                      options={"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10})
        if res.status != 0:
            return None
        return np.clip(res.x[:n], 0.0, None), res.x[n:]

    def timed(self, s, b, a, slowdown: float = 1.0) -> RidePlan:
        """The exact cells of scaled b, a at the nodes s (duration inf where a cell cannot be crossed)."""
        v = np.sqrt(b) * self.v_max
        a = a * self.a_max
        n = s.size
        durations, qs, jerks = np.empty(n - 1), np.empty(n - 1), np.empty(n - 1)
        ev, ea = np.empty(n - 1), np.empty(n - 1)
        total = _ride.plan_cells(s, v, a, self.kinds, durations, qs, jerks, ev, ea)
        return RidePlan(s, v, a, self.kinds, durations, qs, jerks, ev, ea,
                        float(durations.sum()) if np.isfinite(total) else math.inf, slowdown)


def _excess(plan: RidePlan, vlim, limits) -> float:
    """The largest factor by which the exact motion exceeds a limit (at most 1: none). V_lim is monotone
    over each cell, so the lower of its ends bounds it there."""
    s, v, a, qs, jerks, ev, ea = plan.s, plan.v, plan.a, plan.qs, plan.jerks, plan.entry_v, plan.entry_a
    reg = plan.kinds == _ride.REGULAR
    h = np.diff(s)
    v0, a0, q = ev[reg], ea[reg], qs[reg]
    b0, b1 = v0 ** 2, v[1:][reg] ** 2
    inside = (q < 0.0) & (a0 > 0.0) & (-a0 / np.where(q < 0.0, q, -1.0) < h[reg])  # b's top inside the cell
    b_top = np.maximum(b0, b1)
    b_top = np.where(inside, np.maximum(b_top, b0 - a0 ** 2 / np.where(q < 0.0, q, -1.0)), b_top)
    caps = np.minimum(np.minimum(vlim[:-1], vlim[1:]), limits.v_max)
    cell_cap = caps[reg]
    speed = np.sqrt(b_top) / np.where(cell_cap > 0, cell_cap, 1e-300)
    jerk = np.abs(q) * np.sqrt(b_top) / limits.j_max
    acc = np.abs(np.r_[ea, a[-1]]).max() / limits.a_max
    ends = np.abs(jerks[~reg]).max(initial=0.0) / limits.j_max
    end_speed = np.r_[v[1] / max(caps[0], 1e-300), ev[-1] / max(caps[-1], 1e-300)]
    return float(max(speed.max(initial=0.0), end_speed.max(), np.sqrt(acc), np.cbrt(max(jerk.max(initial=0.0), ends))))


def ride_plan(s: np.ndarray, vlim: np.ndarray, limits, v_start: np.ndarray, iterations: int) -> RidePlan | None:
    """The ride plan on nodes s [m] with V_lim there, started from speeds v_start [m/s] at the nodes (a
    jerk-feasible profile's); None where it cannot be built (a node at rest inside the path, too few nodes)."""
    v_max = limits.v_max
    caps = _node_caps(vlim, v_max)
    if s.size < 5 or np.any(caps[1:-1] <= REST_FRACTION * v_max) or np.any(np.diff(s) <= 0.0):
        return None
    prog = _Programme(s, caps, v_max, limits.a_max, limits.j_max)
    growth = GROWTH
    start = np.minimum(np.asarray(v_start, dtype=float) / v_max, caps / v_max)
    trust2 = np.minimum(prog.cap2, ((1 + growth) * start + growth * GROWTH_FLOOR_FRACTION) ** 2)
    b_at, best, last, stalls = start ** 2, None, np.inf, 0
    for _ in range(iterations):
        solved = prog.solve(trust2, b_at)
        if solved is None:
            break
        b, a = solved
        timed = prog.timed(s, b, a)
        if np.isfinite(timed.duration) and (best is None or timed.duration < best.duration):
            best = timed
        if not timed.duration < last * (1 - STALL):
            growth *= SHRINK
            stalls += 1
            if stalls >= MAX_STALLS:
                break  # the region has shrunk so far that the rest would gain a few hundredths of a percent
        last = min(last, timed.duration)
        b_at = b
        trust2 = np.minimum(prog.cap2, ((1 + growth) * np.sqrt(b) + growth * GROWTH_FLOOR_FRACTION) ** 2)
    if best is None:
        return None
    excess = _excess(best, vlim, limits)
    if excess <= SAFETY:
        return best
    slow = SAFETY / excess
    slowed = prog.timed(s, (best.v * slow / v_max) ** 2, best.a * slow ** 2 / limits.a_max, slow)
    return slowed if np.isfinite(slowed.duration) and _excess(slowed, vlim, limits) <= 1.0 else None
