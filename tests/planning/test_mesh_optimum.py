"""A box drawn as a mesh is planned round as the primitive box is: the grid's bound costs under 0.1 %."""
import numpy as np
import pytest
import trimesh
import yaml

from cobotplan.batch.tasks import plan_settings
from cobotplan.model.cell import load_cell
from cobotplan.planning.plan import plan_move
from cobotplan.planning.stages import verify_move

pytestmark = pytest.mark.slow

LO, HI = np.array([0.25, -0.1, 0.0]), np.array([0.45, 0.1, 0.32])
CELL = {
    "name": "block",
    "limits": {"v_max": 0.2, "a_max": 0.4, "j_max": 1.0},
    "points": {"P": [0.35, -0.3, 0.2], "Q": [0.35, 0.3, 0.2]},
    "sequences": [{"name": "S", "moves": [{"start": "P", "end": "Q"}]}],
    "optimizer": {"seed": 3},
}


def _plan(tmp_path, obstacle):
    cell_file = tmp_path / f"{obstacle['shape']}.yaml"
    cell_file.write_text(yaml.safe_dump({**CELL, "obstacles": [obstacle]}))
    cell = load_cell(cell_file)
    move = cell.moves[0]
    plan = plan_move(move, cell.bounds, plan_settings(cell), np.random.SeedSequence(3))
    assert plan.feasible and verify_move(move, plan.trajectory).ok
    return plan


def test_a_mesh_box_and_the_primitive_box_give_the_same_optimum(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    box = trimesh.creation.box(HI - LO, transform=trimesh.transformations.translation_matrix((LO + HI) / 2))
    box.export(tmp_path / "box.stl")
    primitive = _plan(tmp_path, {"name": "block", "shape": "box", "min": LO.tolist(), "max": HI.tolist(),
                                 "margin": 0.02})
    mesh = _plan(tmp_path, {"name": "block", "shape": "mesh", "file": "box.stl", "margin": 0.02, "grid_m": 0.004})
    assert mesh.time_s == pytest.approx(primitive.time_s, rel=1e-3)
    assert mesh.time_s >= primitive.time_s * (1 - 1e-4)   # the grid's lower bound never finds a shortcut
