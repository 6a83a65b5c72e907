"""A mesh that cannot be used is one line naming the field and the file, exit 2, and nothing written."""
import numpy as np
import pytest
import trimesh

from hardening.common import invoke, mini_cell, refused, tree


def _cell(tmp_path, file, **mesh):
    obstacle = {"name": "part", "shape": "mesh", "file": file, **mesh}
    return mini_cell(tmp_path, obstacles=[obstacle])


def _write(tmp_path, name, tri_or_bytes):
    path = tmp_path / name
    if isinstance(tri_or_bytes, bytes):
        path.write_bytes(tri_or_bytes)
    else:
        tri_or_bytes.export(path)
    return name


def _open_box():
    box = trimesh.creation.box((0.1, 0.1, 0.1))
    box.update_faces(np.arange(len(box.faces)) > 1)   # one side's two triangles gone: 4 open edges
    return box


def _fin():
    """Three triangles on one edge: no solid and no surface has that."""
    v = np.array([[0, 0, 0], [0.1, 0, 0], [0.05, 0.1, 0], [0.05, -0.1, 0], [0.05, 0, 0.1]], float)
    return trimesh.Trimesh(v, [[0, 1, 2], [0, 1, 3], [0, 1, 4]], process=False)


@pytest.mark.parametrize("name, content, mesh, needles", [
    ("broken.stl", b"solid part\nfacet normal 0 0 1\n outer loop\n vertex 0 0", {}, ["obstacles.0.file", "broken.stl"]),
    ("broken.obj", b"v 0 0 0\nv 1 0 0\nf 1 2 9\n", {}, ["cannot be read as OBJ", "broken.obj"]),
    ("empty.stl", b"", {}, ["has no triangles", "empty.stl"]),
    ("huge.stl", trimesh.creation.box((500.0, 1.0, 1.0)), {}, ["more than 100 m", "(is the unit mm?)"]),
    ("huge_scaled.stl", trimesh.creation.box((3.0, 3.0, 3.0)), {"scale": 100.0}, ["more than 100 m"]),
    ("fin.stl", _fin(), {"closed": False}, ["not manifold: 1 edges", "fin.stl"]),
    ("open.stl", _open_box(), {}, ["not watertight: 4 open edges", "closed: false"]),
    ("part.step", b"ISO-10303-21;", {}, ["must be one of .stl, .obj, .ply"]),
])
def test_an_unusable_mesh_is_one_line(tmp_path, name, content, mesh, needles):
    cell = _cell(tmp_path, _write(tmp_path, name, content), **mesh)
    before = tree(tmp_path)
    refused(invoke("check", cell), *needles)
    refused(invoke("optimize", cell, "-o", tmp_path / "out", "--no-figures"), "obstacles.0.file")
    assert tree(tmp_path) == before


def test_a_mesh_outside_the_cells_folder_or_missing_is_refused(tmp_path):
    (tmp_path / "cell").mkdir()
    trimesh.creation.box((0.1, 0.1, 0.1)).export(tmp_path / "outside.stl")
    refused(invoke("check", _cell(tmp_path / "cell", "../outside.stl")), "outside the cell's folder", "../outside.stl")
    refused(invoke("check", _cell(tmp_path / "cell", str(tmp_path / "outside.stl"))), "outside the cell's folder")
    refused(invoke("check", _cell(tmp_path / "cell", "missing.stl")), "no such file", "missing.stl")


def test_too_many_triangles_is_refused(tmp_path, monkeypatch):
    import cobotplan.geometry.mesh as mesh

    monkeypatch.setattr(mesh, "MAX_TRIANGLES", 100)
    cell = _cell(tmp_path, _write(tmp_path, "fine.stl", trimesh.creation.icosphere(subdivisions=2, radius=0.05)))
    refused(invoke("check", cell), "320 triangles: more than 100")


def test_a_grid_too_fine_for_the_budget_is_refused(tmp_path):
    cell = _cell(tmp_path, _write(tmp_path, "big.stl", trimesh.creation.box((1.0, 1.0, 1.0))), grid_m=0.001)
    refused(invoke("check", cell), "obstacles.0.grid_m", "grid nodes")


def test_an_open_surface_loads_with_closed_false(tmp_path):
    import json

    cell = _cell(tmp_path, _write(tmp_path, "open.stl", _open_box()), closed=False)
    res = invoke("check", cell, "--json")
    assert res.exit_code == 0, res.output
    meshes = json.loads(res.stdout)["meshes"]
    assert [(m["name"], m["watertight"], m["open_edges"], m["triangles"]) for m in meshes] == [("part", False, 4, 10)]
