"""A mesh is drawn decimated within its budget, every part of it kept (no small part collapsed away)."""
import numpy as np
import trimesh

from cobotplan.output.meshes import decimated


def test_the_conveyor_is_drawn_within_the_budget_with_every_part():
    tri = trimesh.load("configs/parts/conveyor.stl")
    v, f = np.asarray(tri.vertices), np.asarray(tri.faces)
    for budget in (4000, 1500):
        dv, df = decimated(v, f, budget)
        assert 0.5 * budget < len(df) <= budget
        used = dv[df.ravel()]
        assert np.allclose(used.min(axis=0), v.min(axis=0), atol=1.0)   # mm: the legs' feet are still there
        assert np.allclose(used.max(axis=0), v.max(axis=0), atol=1.0)
        parts = trimesh.Trimesh(dv, df, process=False).split(only_watertight=False)
        assert len(parts) >= len(tri.split(only_watertight=False))       # no part vanished


def test_a_small_mesh_is_drawn_as_it_is():
    box = trimesh.creation.box((1.0, 1.0, 1.0))
    dv, df = decimated(box.vertices, box.faces, 4000)
    assert np.array_equal(df, box.faces)
