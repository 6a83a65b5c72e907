"""A thin open surface (closed: false) has no inside: the search keeps its margin from the triangles."""
import numpy as np
import pytest
import trimesh
import yaml

from cobotplan.batch.tasks import plan_settings
from cobotplan.model.cell import load_cell
from cobotplan.planning.plan import plan_move
from cobotplan.planning.stages import verify_move

pytestmark = pytest.mark.slow


def test_a_thin_open_surface_is_kept_out_by_its_margin(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    # a vertical sheet of two triangles across the straight line, 0.3 m wide, 0.35 m tall
    sheet = trimesh.Trimesh([[0.3, 0.0, 0.0], [0.6, 0.0, 0.0], [0.6, 0.0, 0.35], [0.3, 0.0, 0.35]],
                            [[0, 1, 2], [0, 2, 3]], process=False)
    sheet.export(tmp_path / "sheet.stl")
    cell = {"name": "sheet", "limits": {"v_max": 0.2, "a_max": 0.4, "j_max": 1.0},
            "points": {"P": [0.45, -0.15, 0.2], "Q": [0.45, 0.15, 0.2]},
            "obstacles": [{"name": "sheet", "shape": "mesh", "file": "sheet.stl", "closed": False, "margin": 0.05}],
            "sequences": [{"name": "S", "moves": [{"start": "P", "end": "Q"}]}],
            "optimizer": {"seed": 2, "iterations": 2000}}
    (tmp_path / "cell.yaml").write_text(yaml.safe_dump(cell))
    loaded = load_cell(tmp_path / "cell.yaml")
    move = loaded.moves[0]
    line = move.start + np.linspace(0, 1, 100)[:, None] * (move.end - move.start)
    assert move.keepouts.clearance(line, exact=True).min() < -0.04          # the line crosses the sheet
    plan = plan_move(move, loaded.bounds, plan_settings(loaded), np.random.SeedSequence(2))
    assert plan.feasible and verify_move(move, plan.trajectory).ok
    distance = loaded.obstacles[0].signed_distance(plan.trajectory.xyz)   # unsigned: the sheet has no inside
    assert distance.min() >= 0.05 - 1e-9
    assert distance.min() < 0.06                                           # it goes round close to the margin
