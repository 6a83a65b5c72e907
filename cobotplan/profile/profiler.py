"""Whole-path jerk-limited velocity profiling: the public front door.

    grid = PathGrid.for_path(path)        # basis precomputed for the knot vector
    profile = grid.profile(path.ctrl, limits)
    profile.duration, profile.segments, profile.evaluate(times)
"""
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from cobotplan.profile.limits import Limits, SpeedCaps, kernel_limits
from cobotplan.path.bspline import BSpline, span_grid
from cobotplan.path._kernels import grid_basis
from cobotplan.path.quadrature import gauss_legendre
from cobotplan.profile import _scurve
from cobotplan.profile._core import profile_time
from cobotplan.profile._evaluate import sample_profile
from cobotplan.profile._plan import plan_profile
from cobotplan.profile._sampling import sample_path
from cobotplan.profile._vlimit import binding_component, vlim_component
from cobotplan.profile.ride import RidePlan, ride_cell_count, ride_nodes, ride_plan
from cobotplan.profile.types import PlanStatus, ProfilerSettings, SegmentBinding, Segmentation, VLimitComponent

_GL_X, _GL_W = gauss_legendre(3)  # short pieces up to critical points


@dataclass(frozen=True)
class PathSamples:
    """The path on the coarse grid: parameters, arc length, curvature and V_lim."""

    u: np.ndarray
    s: np.ndarray
    kappa: np.ndarray
    vlim: np.ndarray
    crit_u: np.ndarray
    crit_s: np.ndarray
    crit_v: np.ndarray

    @property
    def length(self) -> float:
        return float(self.s[-1])


@dataclass(frozen=True)
class Segment:
    """One S-curve between consecutive nodes."""

    s_start: float
    s_end: float
    v_start: float
    v_peak: float
    v_end: float
    t_cruise: float
    duration: float
    binding: SegmentBinding  # the limit that shapes it


@dataclass(frozen=True)
class Profile:
    limits: Limits
    node_s: np.ndarray
    node_v: np.ndarray
    seg_cap: np.ndarray
    seg_a: np.ndarray   # plateau acceleration of each segment's changes (m/s^2): a_max, or gentler (grid plan)
    seg_vp: np.ndarray
    seg_tc: np.ndarray
    status: PlanStatus
    rounds: int
    segmentation: Segmentation
    duration: float
    samples: PathSamples = field(repr=False)
    ride: RidePlan | None = field(default=None, repr=False)  # the ride plan's exact cells, when it is the plan

    @property
    def length(self) -> float:
        return self.samples.length

    @cached_property
    def segments(self) -> list[Segment]:
        if self.ride is not None:
            return self._ride_segments()
        lim = self.limits
        out = []
        for i in range(self.node_s.size - 1):
            v0, vp, v1, tc, a = self.node_v[i], self.seg_vp[i], self.node_v[i + 1], self.seg_tc[i], self.seg_a[i]
            dur = _scurve.segment_duration(v0, vp, v1, tc, a, lim.j_max)
            if vp >= lim.v_max * (1 - 1e-12):
                binding = SegmentBinding.V_MAX
            elif self.seg_cap[i] < lim.v_max and vp >= self.seg_cap[i] * (1 - 1e-12) or a < lim.a_max * (1 - 1e-12):
                binding = SegmentBinding.CAP  # capped by V_lim, or a change spread over its cell at V_lim's pace
            elif max(vp - v0, vp - v1) * lim.j_max >= lim.a_max**2:
                binding = SegmentBinding.A_MAX
            else:
                binding = SegmentBinding.J_MAX
            out.append(Segment(float(self.node_s[i]), float(self.node_s[i + 1]), float(v0), float(vp),
                               float(v1), float(tc), float(dur), binding))
        return out

    def _ride_segments(self) -> list[Segment]:
        """A segment per ride cell: it binds V_lim where a node rides it, else the acceleration or the jerk."""
        lim, r = self.limits, self.ride
        caps = np.minimum(self.seg_cap, lim.v_max)
        out = []
        for i in range(r.s.size - 1):
            v0, v1 = float(r.v[i]), float(r.v[i + 1])
            vp = max(v0, v1)
            if vp >= lim.v_max * (1 - 1e-6):
                binding = SegmentBinding.V_MAX
            elif vp >= caps[i] * (1 - 1e-6):
                binding = SegmentBinding.CAP
            elif max(abs(r.a[i]), abs(r.a[i + 1])) >= lim.a_max * (1 - 1e-6):
                binding = SegmentBinding.A_MAX
            else:
                binding = SegmentBinding.J_MAX
            out.append(Segment(float(r.s[i]), float(r.s[i + 1]), v0, vp, v1, 0.0, float(r.durations[i]), binding))
        return out

    def evaluate(self, times) -> np.ndarray:
        """Columns s, v, a, j (tangential) at the given sorted times."""
        t = np.ascontiguousarray(np.atleast_1d(np.asarray(times, dtype=float)))
        if self.ride is not None:
            return self.ride.evaluate(t)
        return sample_profile(self.node_s, self.node_v, self.seg_vp, self.seg_tc, self.seg_a, self.node_s.size,
                              self.limits.j_max, t)

    def vlim_components(self) -> dict[VLimitComponent, np.ndarray]:
        """Each component of V_lim on the grid (for reports and figures)."""
        lim = self.limits
        return {
            c: np.array([vlim_component(k, int(c), lim.v_max, lim.a_max, lim.j_max, lim.chord_error, lim.dt)
                         for k in self.samples.kappa])
            for c in VLimitComponent
        }

    def _crit_kappa(self) -> np.ndarray:
        return np.interp(self.samples.crit_u, self.samples.u, self.samples.kappa)

    def critical_bindings(self) -> list[VLimitComponent]:
        """Which component of V_lim binds at each critical point."""
        lim = self.limits
        out = []
        for k in self._crit_kappa():
            out.append(VLimitComponent(binding_component(float(k), lim.v_max, lim.a_max, lim.j_max,
                                                         lim.chord_error, lim.dt)))
        return out


def _curvature_binds(samples: PathSamples, limits: Limits) -> bool:
    return samples.crit_s.size > 0 or bool(np.min(samples.vlim) < limits.v_max)


class PathGrid:
    """Basis functions of one knot vector at the sampling grid, computed once.

    The optimiser keeps one PathGrid per move and profiles every candidate's
    control points through it.
    """

    def __init__(self, knots: np.ndarray, order: int, n_ctrl: int, settings: ProfilerSettings = ProfilerSettings(),
                 extra_u: np.ndarray | None = None):
        """extra_u: parameters sampled besides the grid's (a speed cap's breakpoints: V_lim then bends
        only at samples, where the planner sees it)."""
        self.knots = np.ascontiguousarray(knots, dtype=float)
        self.order = int(order)
        self.n_ctrl = int(n_ctrl)
        self.settings = settings
        spans = max(int(np.count_nonzero(np.diff(np.unique(self.knots)) > 0)), 1)
        cells = max(settings.cells_per_span, -(-settings.min_cells // spans))  # short splines get more per span
        u = span_grid(self.knots, self.order, cells)
        if extra_u is not None:
            u = np.unique(np.concatenate([u, np.clip(extra_u, u[0], u[-1])]))
        self.u = np.ascontiguousarray(u)
        self.g_spans, self.g_basis = grid_basis(self.knots, self.order, self.n_ctrl, self.u, 2)

    @classmethod
    def for_path(cls, path: BSpline, settings: ProfilerSettings = ProfilerSettings(),
                 extra_u: np.ndarray | None = None) -> "PathGrid":
        return cls(path.knots, path.order, path.ctrl.shape[0], settings, extra_u)

    def sample(self, ctrl: np.ndarray, limits: Limits, caps: SpeedCaps | None = None) -> PathSamples:
        m = self.u.size
        s, kappa, vl = np.empty(m), np.empty(m), np.empty(m)
        nc = self.settings.max_critical
        cu, cs, cv = np.empty(nc), np.empty(nc), np.empty(nc)
        n = sample_path(self.knots, self.order, np.ascontiguousarray(ctrl, dtype=float), self.u,
                        self.g_spans, self.g_basis, _GL_X, _GL_W,
                        kernel_limits(limits, caps), s, kappa, vl, cu, cs, cv)
        # The hot path's 4th-order lengths are enough to rank candidates; a profile that is reported
        # gets exact ones (adaptive quadrature: near-cusps defeat any fixed rule).
        path = BSpline(np.asarray(ctrl, dtype=float), self.order, self.knots)
        s = path.arc_length(self.u)
        cs = path.arc_length(cu[:n]) if n else cs[:0]
        return PathSamples(self.u, s, kappa, vl, cu[:n].copy(), np.atleast_1d(cs).copy(), cv[:n].copy())

    def profile(self, ctrl: np.ndarray, limits: Limits, caps: SpeedCaps | None = None) -> Profile:
        """The profile under limits and, where given, an extra speed cap along the path."""
        samples = self.sample(ctrl, limits, caps)
        p = plan_profile(self.knots, self.order, np.ascontiguousarray(ctrl, dtype=float), kernel_limits(limits, caps),
                         samples.u, samples.s, samples.vlim, samples.crit_u, samples.crit_s, samples.crit_v,
                         samples.crit_s.size, self.settings.kernel_tuple)
        n, m = p.n, p.n - 1
        planned = Profile(limits, p.node_s[:n].copy(), p.node_v[:n].copy(), p.seg_cap[:m].copy(),
                          p.seg_a[:m].copy(), p.seg_vp[:m].copy(), p.seg_tc[:m].copy(), PlanStatus(p.status),
                          int(p.rounds), Segmentation(p.kind), float(p.duration), samples)
        if self.settings.ride_cells <= 0 or not planned.status.trusted or not _curvature_binds(samples, limits):
            return planned  # where no curvature binds, the compiled plan's S-curves are already the optimum
        return self._faster_ride(ctrl, limits, caps, planned)

    def _faster_ride(self, ctrl: np.ndarray, limits: Limits, caps: SpeedCaps | None, planned: Profile) -> Profile:
        """The ride plan, started from planned (nodes even in its time), where it is faster; else planned."""
        st = self.settings
        t = np.linspace(0.0, planned.duration, 4 * st.ride_cells + 1)
        state = planned.evaluate(t)

        def pace(s):
            return np.interp(s, state[:, 0], state[:, 1])

        lim = kernel_limits(limits, caps)
        _, s, vlim = ride_nodes(self.knots, self.order, np.ascontiguousarray(ctrl, dtype=float), lim,
                                planned.samples, pace, ride_cell_count(planned.duration, limits, st.ride_cells),
                                st.ride_slow_floor)
        ride = ride_plan(s, vlim, limits, pace(s), st.ride_iterations)
        if ride is None or not ride.duration < planned.duration:
            return planned
        m = s.size - 1
        cell_cap = np.minimum(vlim[:-1], vlim[1:])
        return Profile(limits, ride.s, ride.v, cell_cap, np.maximum(np.abs(ride.a[:-1]), np.abs(ride.a[1:])),
                       np.maximum(ride.v[:-1], ride.v[1:]), np.zeros(m), PlanStatus.OK, 1, Segmentation.RIDE,
                       ride.duration, planned.samples, ride)

    def time(self, ctrl: np.ndarray, limits_array: np.ndarray):
        """The hot path: a ProfileTime (duration, status code, length) without building result objects."""
        st = self.settings
        return profile_time(self.knots, self.order, ctrl, self.u, self.g_spans, self.g_basis,
                            _GL_X, _GL_W, limits_array, st.kernel_tuple)

    @property
    def kernel_args(self) -> tuple:
        """The grid arrays in the order the compiled kernels take them."""
        return (self.knots, self.order, self.u, self.g_spans, self.g_basis, _GL_X, _GL_W)


def profile_path(path: BSpline, limits: Limits, settings: ProfilerSettings = ProfilerSettings(),
                 caps: SpeedCaps | None = None) -> Profile:
    return PathGrid.for_path(path, settings, None if caps is None else caps.u).profile(path.ctrl, limits, caps)


def profile_any_path(path: BSpline, limits: Limits, attempts: int = 4, ride: bool = True) -> Profile:
    """A path of any size (a user's CSV of thousands of waypoints): node budgets that grow with its
    knot spans, doubled while the planner runs out of nodes (the defaults suit the optimiser's paths).
    ride=False: the compiled plans only."""
    spans = path.ctrl.shape[0] - path.order + 1
    base = ProfilerSettings() if ride else ProfilerSettings().compiled_only
    settings = replace(base, max_nodes=max(base.max_nodes, 8 * spans), max_critical=max(base.max_critical, 4 * spans))
    profile = profile_path(path, limits, settings)
    for _ in range(attempts - 1):
        if profile.status.trusted:
            break
        settings = replace(settings, max_nodes=2 * settings.max_nodes, max_critical=2 * settings.max_critical,
                           max_rounds=2 * settings.max_rounds)
        profile = profile_path(path, limits, settings)
    return profile
