"""Mesh keep-outs: exact distances against trimesh's, the grid a lower bound within its stated bound, the
tool-envelope cover, and the cache."""
import numpy as np
import pytest
import trimesh

from support import mesh_shape

from cobotplan.geometry.shapes import KeepOuts, Role, Shape, ShapeKind


@pytest.fixture(autouse=True)
def own_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))


def _solid():
    """A non-convex solid, one watertight mesh: an L outline extruded 0.15 m."""
    outline = np.array([[0.0, 0.0], [0.30, 0.0], [0.30, 0.20], [0.18, 0.20], [0.18, 0.08], [0.0, 0.08]])
    triangles = np.array([[0, 1, 4], [0, 4, 5], [1, 2, 3], [1, 3, 4]])
    tri = trimesh.creation.extrude_triangulation(outline, triangles, 0.15)
    assert tri.is_watertight and tri.is_volume
    return tri


def _probe_points(tri, rng, n=400):
    """Random points around the part, and points near its vertices and edges, inside and outside."""
    lo, hi = tri.bounds
    around = rng.uniform(lo - 0.1, hi + 0.1, (n, 3))
    vertices = tri.vertices[rng.integers(0, len(tri.vertices), n)] + rng.normal(0, 0.004, (n, 3))
    edges = tri.vertices[tri.edges_unique]
    t = rng.uniform(0, 1, (len(edges), 1))
    on_edges = edges[:, 0] + t * (edges[:, 1] - edges[:, 0])
    near_edges = on_edges[rng.integers(0, len(on_edges), n)] + rng.normal(0, 0.004, (n, 3))
    return np.vstack([around, vertices, near_edges])


def test_the_exact_distance_is_trimeshs_and_the_grid_lies_below_it_within_its_bound(tmp_path):
    rng = np.random.default_rng(7)
    tri = _solid()
    shape = mesh_shape(tmp_path, tri, grid_m=0.01)
    pts = _probe_points(tri, rng)
    exact = shape.signed_distance(pts)
    loaded = trimesh.Trimesh(shape.solid.mesh.vertices, shape.solid.mesh.faces, process=False)   # STL's float32
    reference = -trimesh.proximity.signed_distance(loaded, pts)   # trimesh: positive inside
    # trimesh's closest-point search is a little off at some points just inside a corner (7.6e-6 m, where the
    # faces' own distances show libigl's figure exact): agreement to 1e-5 m, and to 1e-12 m elsewhere
    gap = np.abs(exact - reference)
    assert np.max(gap) < 1e-5 and np.median(gap) < 1e-12
    assert np.any(exact < -0.01) and np.any(exact > 0.05) and np.any(np.abs(exact) < 0.003)
    grid = shape.signed_distance(pts, exact=False)
    bound = shape.solid.grid.bound_m
    assert bound == pytest.approx(np.sqrt(3) / 2 * 0.01)
    assert np.all(grid <= exact + 1e-12)              # a lower bound: the search never sees more room
    assert np.all(grid >= exact - 2 * bound - 1e-12)  # and never more than twice its bound below
    far = np.array([[2.0, 2.0, 2.0]])                 # outside the grid: the bounding box's distance
    assert shape.signed_distance(far, exact=False)[0] <= shape.signed_distance(far)[0]


def test_the_searchs_read_is_the_exact_distance_wherever_it_is_refined(tmp_path):
    """The kernels refine a grid read near the margin: the nearest triangle by the compiled BVH, the side by
    the winding number along two rays. Refined everywhere, it is the exact distance everywhere."""
    from dataclasses import replace

    from cobotplan.geometry.shapes import KeepOuts

    tri = _solid()
    shape = mesh_shape(tmp_path, tri, margin=0.02, grid_m=0.02)
    always = replace(shape, params=shape.solid.row(np.inf))
    pts = _probe_points(tri, np.random.default_rng(9), 600)
    exact = shape.signed_distance(pts)
    from cobotplan.geometry import _sdf

    read = np.array([_sdf.signed_distance(int(always.kind), np.array(always.params), shape.solid.grid.block, *p)
                     for p in pts])
    assert np.max(np.abs(read - exact)) < 1e-12
    near = np.abs(exact) < 2 * shape.solid.grid.bound_m           # where the grid alone cannot tell the side
    assert near.sum() > 100
    keep = KeepOuts((shape,))                                    # the search's rows: refined near the margin
    assert np.allclose(keep.clearance(pts[near]), exact[near] - 0.02, atol=1e-12)
    assert keep.violation(pts[exact < 0.02]) > 0 and keep.violation(pts[exact > 0.0201]) == 0.0


def test_a_mesh_box_has_the_primitive_boxs_distance(tmp_path):
    rng = np.random.default_rng(11)
    tri = trimesh.creation.box((0.4, 0.3, 0.2))
    shape = mesh_shape(tmp_path, tri, grid_m=0.02)
    box = Shape("box", ShapeKind.BOX, (-0.2, -0.15, -0.1, 0.2, 0.15, 0.1), 0.0, Role.OBSTACLE)
    pts = _probe_points(tri, rng)
    assert np.max(np.abs(shape.signed_distance(pts) - box.signed_distance(pts))) < 1e-7   # STL's float32


def test_the_kernels_read_the_mesh_beside_primitives_in_one_keepouts(tmp_path):
    tri = _solid()
    shape = mesh_shape(tmp_path, tri, margin=0.02, grid_m=0.01)
    ball = Shape("ball", ShapeKind.SPHERE, (1.0, 1.0, 1.0, 0.1), 0.02, Role.OBSTACLE)
    keep = KeepOuts((ball, shape))
    rng = np.random.default_rng(3)
    pts = _probe_points(tri, rng, 100)
    exact = np.minimum(ball.signed_distance(pts), shape.signed_distance(pts)) - 0.02
    assert np.allclose(keep.clearance(pts, exact=True), exact)
    assert np.all(keep.clearance(pts) <= exact + 1e-12)
    inside = pts[exact < -0.01]
    assert keep.violation(inside) > 0.0
    clear = pts[keep.clearance(pts) > 0.0]
    assert clear.size and keep.violation(clear) == 0.0


def test_a_grown_mesh_covers_the_tool_envelope_cylinder(tmp_path):
    """The tool envelope (a vertical cylinder around the tool point) is kept clear through balls on its axis:
    no point of the cylinder is nearer the mesh than the cover's clearance says."""
    from cobotplan.arm.reach import ToolEnvelope
    from cobotplan.model.cell import _enveloped

    tri = _solid()
    shape = mesh_shape(tmp_path, tri, grid_m=0.01)
    env = ToolEnvelope(radius_m=0.05, below_m=0.02, above_m=0.18)
    grown = _enveloped(shape, env)
    rng = np.random.default_rng(5)
    centres = _probe_points(tri, rng, 60)[::3] + np.array([0.0, 0.0, 0.1])
    cover = grown.signed_distance(centres)
    assert np.all(grown.signed_distance(centres, exact=False) <= cover + 1e-12)
    a = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    ring = np.column_stack([0.05 * np.cos(a), 0.05 * np.sin(a)])
    for c, d in zip(centres, cover):
        cylinder = np.array([[c[0] + x, c[1] + y, c[2] + z] for x, y in ring for z in np.linspace(-0.02, 0.18, 9)])
        assert shape.signed_distance(cylinder).min() >= d - 1e-12


def test_the_grid_cache_is_reused_and_rebuilt_when_the_file_changes(tmp_path):
    first = mesh_shape(tmp_path, _solid(), grid_m=0.02)
    assert not first.solid.grid.cached
    again = mesh_shape(tmp_path, _solid(), grid_m=0.02)
    assert again.solid.grid.cached
    assert np.array_equal(again.solid.grid.values, first.solid.grid.values)
    moved = _solid()
    moved.apply_translation([0.05, 0.0, 0.0])
    changed = mesh_shape(tmp_path, moved, grid_m=0.02)
    assert not changed.solid.grid.cached
    p = np.array([[0.32, 0.1, 0.07]])
    assert changed.signed_distance(p, exact=False)[0] < first.signed_distance(p, exact=False)[0]
    finer = mesh_shape(tmp_path, moved, grid_m=0.015)   # a setting that changes the values: a new grid
    assert not finer.solid.grid.cached
