"""Setpoints are checked against a mesh's triangles, never its grid: a corner clipped between the search's
check points is caught; RRT*'s validity test reads the mesh as the search does."""
import numpy as np
import pytest
import trimesh

from support import mesh_shape

from cobotplan.geometry.shapes import KeepOuts
from cobotplan.path.bspline import BSpline
from cobotplan.profile.limits import Limits
from cobotplan.profile.profiler import profile_path
from cobotplan.profile.setpoints import interpolate
from cobotplan.verification.checks import verify_setpoints

MARGIN = 0.02


@pytest.fixture(autouse=True)
def own_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))


def _post(tmp_path):
    """A post whose vertical edge at x = 0.2, y = 0 the line below passes 1 cm outside of."""
    post = trimesh.creation.box((0.1, 0.1, 0.4), transform=trimesh.transformations.translation_matrix([0.25, 0.05, 0.2]))
    return mesh_shape(tmp_path, post, name="post", margin=MARGIN, grid_m=0.01)


def test_a_corner_clipped_between_the_check_points_fails_verify(tmp_path):
    post = _post(tmp_path)
    shift = 0.01 * np.sqrt(2.0)
    a, b = np.array([0.0, 0.2 - shift, 0.3]), np.array([0.4, -0.2 - shift, 0.3])
    checks = a + np.linspace(0.0, 1.0, 10)[:, None] * (b - a)
    assert np.all(post.signed_distance(checks) >= MARGIN)            # every check point is clear
    path = BSpline.line(a, b)
    limits = Limits()
    traj = interpolate(path, profile_path(path, limits))
    report = verify_setpoints(traj.t, traj.xyz, limits, KeepOuts((post,)), a, b)
    assert [c.name for c in report.checks if not c.ok] == ["clearance deficit"]
    (row,) = report.clearances
    assert row["name"] == "post" and row["min_distance_m"] == pytest.approx(0.01, abs=1e-4)   # exact, not a grid's


def test_rrt_validity_reads_the_mesh(tmp_path):
    from cobotplan.baselines.rrt import RRTQuery, RRTSettings, state_validity

    keep = KeepOuts((_post(tmp_path),))
    bounds = np.array([[-1.0, 1.0], [-1.0, 1.0], [0.0, 1.0]])
    valid = state_validity(RRTQuery("M", np.zeros(3), np.ones(3), bounds, keep.kinds, keep.params, keep.grid,
                                    keep.margins, RRTSettings(), seed=1))
    assert not valid([0.25, 0.05, 0.2])               # inside
    assert not valid([0.19, 0.05, 0.2])               # within the margin of a face
    assert not valid([0.2 - 0.012, -0.012, 0.2])      # within the margin of the edge (1.7 cm from it)
    assert valid([0.2 - 0.016, -0.016, 0.2])          # 2.26 cm from the edge: clear, read exactly
    assert valid([0.6, 0.6, 0.6])
