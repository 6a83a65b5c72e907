import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from cobotplan.model.cell import load_cell
from cobotplan.cli import app

PAPER = "configs/paper_cell.yaml"
STRAIGHT = {"A1-2": 0.4601, "A3-4": 0.8617, "A4-5": 0.7632, "A5-6": 0.1000, "B1-2": 0.4601, "B2-3": 0.7632,
            "B5-6": 0.1000}
MANUAL = {"A2-3": (1.2158, 17.258), "A6-7": (1.3439, 16.772), "B3-4": (1.3180, 18.180), "B4-5": (1.2305, 17.305),
          "B6-7": (1.0594, 15.595)}


def dense(route, n=400):
    return np.vstack([np.linspace(a, b, n) for a, b in zip(route[:-1], route[1:])])


def test_paper_cell_reconstructs_table2():
    from cobotplan.baselines.manual import manual_trajectory

    cell = load_cell(PAPER)
    moves = {m.name: m for m in cell.moves}
    assert set(moves) == set(STRAIGHT) | set(MANUAL)
    manual_cycle = 0.0
    for name, m in moves.items():
        straight_blocked = m.keepouts.violation(np.linspace(m.start, m.end, 4000)) > 0
        traj = manual_trajectory(m.route, m.limits)
        manual_cycle += traj.duration
        assert m.keepouts.violation(dense(m.route)) == 0, name
        if name in STRAIGHT:
            assert not straight_blocked, name
            assert abs(np.linalg.norm(m.end - m.start) - STRAIGHT[name]) <= 5e-4
        else:
            assert straight_blocked, name
            length = np.sum(np.linalg.norm(np.diff(m.route, axis=0), axis=1))
            assert length == pytest.approx(MANUAL[name][0], rel=0.02)
            assert traj.duration == pytest.approx(MANUAL[name][1], rel=0.02)
    assert manual_cycle == pytest.approx(132.1, rel=0.01)


def base_config():
    return yaml.safe_load(open(PAPER))


def mutate(path, value):
    cfg = base_config()
    node = cfg
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return cfg


CASES = {
    "point inside obstacle": (("points", "A3"), None, "inside obstacle"),
    "point out of reach": (("points", "A3"), [0.9, 0.9, 0.5], "reach"),
    "point outside bounds": (("points", "A3"), [0.2, 0.7, -0.1], "bounds"),
    "point in robot keep-out": (("points", "A3"), [0.05, 0.05, 0.05], "keep-out", "without the arm"),
    "point at the arm's base": (("points", "A3"), [0.05, 0.05, 0.05], "out of the arm's reach"),
    "start equals end": (("sequences", 0, "moves", 0, "end"), "A1", "a move spans at least"),
    "unknown point": (("sequences", 0, "moves", 0, "end"), "Z9", "unknown point"),
    "non-positive limit": (("limits", "v_max"), 0.0, "v_max"),
    "unknown key": (("robot", "colour"), "red", "unknown key"),
    # within coworker_right's margin, yet within the arm's reach
    "point in active safety area": (("points", "A3"), [0.1, 0.63, 0.2], "safety area"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_bad_cells_name_the_field(tmp_path, case):
    path, value, needle, *without_arm = CASES[case]
    cfg = base_config()
    if value is None:   # inside the first fixture
        fx = cfg["obstacles"][4]
        value = [0.5 * (a + b) for a, b in zip(fx["min"], fx["max"])]
    cfg = mutate(path, value)
    if without_arm:
        del cfg["robot"]["arm"]
    f = tmp_path / "cell.yaml"
    f.write_text(yaml.safe_dump(cfg))
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["optimize", str(f), "-o", str(out)])
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and needle in lines[0], res.output
    assert not out.exists()


def test_malformed_yaml(tmp_path):
    f = tmp_path / "cell.yaml"
    f.write_text("name: [unclosed\n")
    res = CliRunner().invoke(app, ["optimize", str(f)])
    assert res.exit_code == 2 and "malformed YAML" in res.output
