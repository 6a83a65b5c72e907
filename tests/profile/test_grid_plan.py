"""The grid plan: merging critical points, one monotone change per cell, refinement."""
import numpy as np
import pytest

from cobotplan.profile.limits import Limits
from cobotplan.path.bspline import BSpline
from cobotplan.profile import _grid_plan as grid
from cobotplan.profile._scurve import segment_phases
from cobotplan.profile.profiler import profile_path
from cobotplan.profile.setpoints import interpolate
from cobotplan.profile.types import ProfilerSettings, Segmentation
from support import topp_paths

FAST_JERK = Limits(j_max=1000.0)


def test_merge_keeps_order_and_marks_critical_points():
    u = np.linspace(0, 1, 6)
    s = u * 2.0
    v = np.full(6, 0.1)
    cu, cs, cv = np.array([0.3, 0.6]), np.array([0.6, 1.2]), np.array([0.05, 0.04])
    out_u, out_s, out_v = np.empty(8), np.empty(8), np.empty(8)
    is_crit = np.zeros(8, dtype=bool)
    n = grid.merge_critical(u, s, v, cu, cs, cv, 2, out_u, out_s, out_v, is_crit)
    assert n == 7  # s = 0.6 is new; s = 1.2 is already a sample: kept once
    assert np.all(np.diff(out_s[:n]) > 0)
    assert list(np.flatnonzero(is_crit[:n])) == [2]
    assert out_v[2] == 0.05


def test_cells_are_monotone_and_under_their_node_caps(rng):
    path = BSpline(rng.uniform(-0.4, 0.4, size=(8, 3)))
    prof = profile_path(path, FAST_JERK)
    assert prof.segmentation is Segmentation.GRID
    v0, v1 = prof.node_v[:-1], prof.node_v[1:]
    np.testing.assert_array_equal(prof.seg_vp, np.maximum(v0, v1))  # no peak above either end
    assert np.all((prof.seg_a > 0) & (prof.seg_a <= FAST_JERK.a_max))
    # the profile inside every cell stays between its node velocities
    dur, jerk = np.empty(7), np.empty(7)
    for i in range(prof.seg_vp.size):
        segment_phases(v0[i], prof.seg_vp[i], v1[i], prof.seg_tc[i], prof.seg_a[i], FAST_JERK.j_max, dur, jerk)
        assert dur[:3].sum() == 0 or dur[4:].sum() == 0
    # each cell covers exactly its length
    t_nodes = np.concatenate([[0], np.cumsum([g.duration for g in prof.segments])])
    np.testing.assert_allclose(prof.evaluate(t_nodes)[:, 0], prof.node_s, rtol=0, atol=1e-12)
    assert prof.duration == pytest.approx(t_nodes[-1], rel=1e-12)


def test_straight_line_is_the_trapezoid_as_jerk_grows():
    length, n = 0.5, 101
    s, v = np.linspace(0, length, n), np.full(n, 0.1)
    caps, node_v, seg_cap, seg_a, seg_vp, seg_tc = (np.empty(n) for _ in range(6))
    trapezoid = length / 0.1 + 0.1 / 0.1
    times = [grid.plan_cells(s, v, n, 0.1, 0.1, j, 0.02, caps, node_v, seg_cap, seg_a, seg_vp, seg_tc)
             for j in (1e2, 1e4, 1e6)]
    assert times[0] > times[1] > times[2] >= trapezoid
    assert times[2] == pytest.approx(trapezoid, rel=1e-4)


def test_refinement_only_speeds_up(rng):
    for _ in range(3):
        path = BSpline(rng.uniform(-0.4, 0.4, size=(8, 3)))
        coarse = profile_path(path, FAST_JERK, ProfilerSettings(refine_rounds=0, ride_cells=0))
        fine = profile_path(path, FAST_JERK, ProfilerSettings(ride_cells=0))  # the compiled plans only
        assert fine.node_s.size > coarse.node_s.size
        assert fine.duration < coarse.duration


def test_the_gate_follows_jerk_time_against_cell_time():
    length, cells = 1.0, 100  # mean cell 0.01 m: 0.1 s at 0.1 m/s
    assert grid.worth_trying(length, cells + 1, 0.1, 0.1, 1000.0, 0.25)      # jerk phase 1e-4 s
    assert not grid.worth_trying(length, cells + 1, 0.1, 0.1, 0.15, 0.25)    # jerk phase 0.67 s


def test_riding_v_lim_keeps_the_acceleration_smooth():
    """Small changes spread over their cells: without that, the acceleration switches between 0 and
    a_max in every cell it rides (total variation 200-650 a_max on these paths)."""
    for path in topp_paths(np.random.default_rng(20240816)):
        smooth = interpolate(path, profile_path(path, FAST_JERK))
        chatter = interpolate(path, profile_path(path, FAST_JERK, ProfilerSettings(gentle_change=0.0)))

        def variation(traj):
            return np.abs(np.diff(traj.a)).sum() / FAST_JERK.a_max

        assert variation(smooth) <= 50 < 150 <= variation(chatter)
        assert smooth.duration <= chatter.duration * 1.001
