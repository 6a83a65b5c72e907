"""The compiled objective against plain references: the reported profile and numpy signed distances."""
import numpy as np
import pytest

from cobotplan.model.cell import load_cell
from cobotplan.planning.problem import MoveProblem

CELL = load_cell("configs/paper_cell.yaml")


def _sdf(kind, p, x):
    """Plain numpy signed distances (negative inside), written independently of geometry/_sdf.py."""
    if kind == 0:  # sphere
        return np.linalg.norm(x - p[:3], axis=1) - p[3]
    if kind == 1:  # box
        q = np.maximum(p[:3] - x, x - p[3:6])
        return np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0)
    if kind == 2:  # vertical cylinder
        dr = np.linalg.norm(x[:, :2] - p[:2], axis=1) - p[2]
        dz = np.maximum(p[3] - x[:, 2], x[:, 2] - p[4])
        q = np.column_stack([dr, dz])
        return np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0)
    return p[3] - np.linalg.norm(x - p[:3], axis=1)  # inside the reach sphere


def _reference_violation(move, points):
    ko = move.keepouts
    return sum(np.maximum(m - _sdf(k, p, points), 0).sum() for k, p, m in zip(ko.kinds, ko.params, ko.margins))


@pytest.mark.parametrize("name", ["A2-3", "B4-5", "A1-2"])
def test_batch_objective_matches_the_references(name, rng):
    move = next(m for m in CELL.moves if m.name == name)
    problem = MoveProblem(move, 8, 4, CELL.bounds, 50)
    base = problem.route_seed(move.route) if move.waypoints.size else problem.straight_seed()
    X = np.vstack([base + rng.normal(0, s, problem.dim) for s in (0.0, 0.005, 0.02, 0.05) for _ in range(25)])
    X = np.clip(X, problem.lower, problem.upper)
    ev = problem.evaluate(X)
    u = np.linspace(0, 1, 50)
    rel = []
    for x, t, v in zip(X, ev.times, ev.violations):
        path = problem.path(x)
        ref_v = _reference_violation(move, path.evaluate(u))
        assert v == pytest.approx(ref_v, rel=1e-9, abs=1e-12)
        if v == 0:
            reported = problem.grid.profile(path.ctrl, move.limits).duration
            rel.append(abs(t - reported) / reported)
        else:
            assert t == np.inf
    # The hot path's arc lengths are 4th order (~1e-7), the reported profile's exact; the planner's
    # corrections are discrete, so a wild candidate may amplify that a little (measured: 3e-6).
    assert len(rel) >= 10
    assert np.median(rel) <= 1e-6 and max(rel) <= 1e-4, (np.median(rel), max(rel))


def test_a_refined_problem_holds_the_same_curve_and_time():
    from cobotplan.model.cell import load_cell
    from cobotplan.planning.problem import MoveProblem

    cell = load_cell("configs/zoo/window_wall.yaml")
    move = cell.moves[0]
    coarse = MoveProblem(move, 8, 4, cell.bounds, 50)
    x = coarse.route_seed(move.route)
    finer, y = coarse.refined(12, x)
    assert finer.n_ctrl == 12 and y.size == 3 * 10
    u = np.linspace(0, 1, 501)
    np.testing.assert_allclose(finer.path(y).evaluate(u), coarse.path(x).evaluate(u), atol=1e-12)
    a, b = coarse.evaluate(x), finer.evaluate(y)
    assert b.times[0] == pytest.approx(a.times[0], rel=2e-3)  # the same curve on a finer grid


@pytest.mark.parametrize("name", ["A2-3", "B4-5"])
def test_a_padded_problem_is_the_reference_with_every_margin_grown(name, rng):
    """padded(n, pad): n check points, margins + pad, no Lipschitz inflation; its violation is the
    plain reference's with the grown margins, and a pad of 0 changes nothing."""
    move = next(m for m in CELL.moves if m.name == name)
    problem = MoveProblem(move, 8, 4, CELL.bounds, 50)
    X = np.clip(problem.route_seed(move.route) + rng.normal(0, 0.01, (20, problem.dim)), problem.lower, problem.upper)
    for pad in (0.0, 0.003):
        padded = problem.padded(120, pad)
        assert padded.check_points == 120 and not padded.conservative
        u = np.linspace(0, 1, 120)
        ko = move.keepouts
        for x, v in zip(X, padded.evaluate(X).violations):
            pts = padded.path(x).evaluate(u)
            want = sum(np.maximum(m + pad - _sdf(k, p, pts), 0).sum() for k, p, m in zip(ko.kinds, ko.params, ko.margins))
            assert v == pytest.approx(want, rel=1e-9, abs=1e-12)


THIN_WALL_CELL = """
name: thin_wall
limits: {v_max: 0.2, a_max: 0.2, j_max: 0.5}
robot: {base: [0.0, 0.0, 0.0], min_distance: 0.2, max_reach: 1.1}
bounds: {x: [-0.2, 0.95], y: [-0.7, 0.7], z: [0.05, 0.6]}
obstacles:
- {shape: box, name: sheet, min: [0.3, -0.005, 0.0], max: [0.7, 0.005, 0.7], margin: 0.01}
points:
  pick: [0.5, -0.25, 0.30]
  place: [0.5, 0.25, 0.30]
sequences:
- name: T
  moves:
  - {start: pick, end: place, waypoints: [[0.8, -0.1, 0.3], [0.8, 0.1, 0.3]]}
"""


def test_the_audit_sees_a_path_slip_through_a_sheet_between_the_check_points(tmp_path):
    from cobotplan.model.cell import load_cell
    from cobotplan.planning.problem import AUDIT_CHECK_FACTOR, AUDIT_DEPTH_M

    cell_file = tmp_path / "thin_wall.yaml"
    cell_file.write_text(THIN_WALL_CELL)
    cell = load_cell(cell_file)
    move = cell.moves[0]
    problem = MoveProblem(move, 8, 4, cell.bounds, 10)  # check points 5.6 cm apart: the sheet's 3 cm fall between
    through, around = problem.straight_seed(), problem.route_seed(move.route)
    assert problem.evaluate(through).violations[0] == 0.0  # the batch evaluation cannot see the sheet
    dense = problem.path(through).evaluate(np.linspace(0, 1, 2001))
    audited = problem.path(through).evaluate(np.linspace(0, 1, AUDIT_CHECK_FACTOR * 10))
    half_gap = 0.5 * np.linalg.norm(np.diff(audited, axis=0), axis=1).max()  # distances are 1-Lipschitz
    assert problem.depth_between_checks(through) == pytest.approx(-move.keepouts.clearance(dense).min(), abs=half_gap)
    assert problem.depth_between_checks(through) > AUDIT_DEPTH_M and not problem.audit().passes(through)
    assert problem.depth_between_checks(around) == 0.0 and problem.audit().passes(around)
