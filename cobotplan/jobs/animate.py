"""`cobotplan animate`: a results directory as one scene of the whole cycle (the page is output/cycle_page.py).

The scene is plain data: the cell's shapes as triangle meshes, its named points, and per method the
moves' setpoints decimated to what the eye needs (about 50 Hz), each sample with its speed, the
tool's nearest clearance and the shape it belongs to, and with an arm its skeleton (base, joint
origins, tool point) from the joints file. Values are rounded, so the page is the same bytes
for the same results.
"""
from pathlib import Path

import numpy as np

from cobotplan.errors import InputError
from cobotplan.output.cycle_page import CycleScene, cycle_page
from cobotplan.output.files import read_table, write_atomic
from cobotplan.output.meshes import drawn_mesh
from cobotplan.output.layout import METHODS, Method, ResultsLayout
from cobotplan.output.results_dir import check_outputs

FRAME_RATE_HZ = 50.0
# the simulated tool's trace (cobotplan simulate: simulation/<move>.csv), drawn beside the plan's
SIMULATED = "simulated"
DRAWN = METHODS + (SIMULATED,)


def _clean(values, digits: int) -> list:
    return [float(f"{float(v):.{digits}g}") for v in np.asarray(values)]


def _arm_skeleton(cell, traj_file: Path, idx: np.ndarray) -> dict:
    """With an arm and its joints file: per sample, the base, every joint origin and the tool point (x, y, z
    lists), for the page's arm skeleton; else nothing."""
    from cobotplan.output.report import read_joints

    joints_path = ResultsLayout.joints_beside(traj_file)
    if cell.arm is None or not joints_path.is_file():
        return {}
    q = read_joints(joints_path, cell.arm.joint_names)[1]
    if len(q) <= idx[-1]:   # cut short: not the joints of this trajectory
        raise InputError(str(joints_path), len(q), f"has fewer rows than its trajectory's {idx[-1] + 1}: not a "
                                                   "joints file of this run")
    q = q[idx]
    points = cell.arm.frames(q)[:, :, :3, 3]
    base = np.broadcast_to(np.asarray(cell.arm.base_xyz, float), (len(q), 1, 3))
    chain = np.concatenate([base, points], axis=1)
    return {f"arm_{axis}": [_clean(row, 5) for row in chain[:, :, k]] for k, axis in enumerate("xyz")}


def _nearest(move, xyz: np.ndarray, names: list[str]) -> tuple[list, list]:
    """Per sample: the clearance to the nearest shape of the move (signed distance minus margin) and its index."""
    shapes = [s for s in move.keepouts.shapes if s.name in names]
    if not shapes:
        return [None] * len(xyz), [None] * len(xyz)
    d = np.column_stack([s.signed_distance(xyz) - s.margin for s in shapes])
    k = np.argmin(d, axis=1)
    return _clean(d[np.arange(len(xyz)), k], 4), [names.index(shapes[i].name) for i in k]


def _trace_file(results: Path, move: str, method: str) -> Path:
    if method == SIMULATED:
        return Path(results) / ResultsLayout.SIMULATION / f"{move}.csv"
    return ResultsLayout(results).trajectory(move, method)


def _simulated_trace(path: Path) -> dict:
    """The simulated tool (t, x, y, z) with its speed by differences."""
    t = read_table(path, ("t", "x", "y", "z"))
    xyz = np.column_stack([t["x"], t["y"], t["z"]])
    step = np.linalg.norm(np.diff(xyz, axis=0), axis=1) / np.maximum(np.diff(t["t"]), 1e-12)
    return {**t, "v": np.concatenate([[0.0], step])}


def load_scene(results: Path, methods: tuple[str, ...] = (Method.OPTIMAL,)) -> CycleScene:
    """The scene of a results directory: its cell from summary.json, its trajectories by method."""
    from cobotplan.jobs.verify import read_summary, recorded_cell

    results = Path(results)
    if not results.is_dir():
        raise InputError("RESULTS_DIR", str(results), "is not a results directory")
    summary = read_summary(ResultsLayout(results).summary)
    if summary is None:
        raise InputError("RESULTS_DIR", str(results), "has no summary.json: run cobotplan optimize first")
    cell, reason = recorded_cell(summary)
    if cell is None:
        raise InputError("RESULTS_DIR", str(results), f"its cell cannot be read: {reason}")
    for m in methods:
        if m not in DRAWN:
            raise InputError("--method", m, f"must be one of {', '.join(DRAWN)}")
    drawn = [(s, drawn_mesh(s)) for s in cell.all_shapes()]
    drawn = [(s, m) for s, m in drawn if m is not None]
    names = [s.name for s, _ in drawn]
    shapes = []
    for s, (v, f) in drawn:
        shapes.append({"name": s.name, "role": s.role.name.lower(), "x": _clean(v[:, 0], 6), "y": _clean(v[:, 1], 6),
                       "z": _clean(v[:, 2], 6), "i": f[:, 0].tolist(), "j": f[:, 1].tolist(), "k": f[:, 2].tolist()})
    points = cell.config.points
    data = {"cell": cell.name, "shapes": shapes,
            "points": {"name": list(points), "x": [p[0] for p in points.values()],
                       "y": [p[1] for p in points.values()], "z": [p[2] for p in points.values()]},
            "v_max": max(m.limits.v_max for m in cell.moves), "methods": {}, "moves": []}
    for method in methods:
        moves = []
        for move in cell.moves:
            f = _trace_file(results, move.name, method)
            if not f.is_file():
                continue
            t = read_table(f, ("t", "x", "y", "z", "v")) if method != SIMULATED else _simulated_trace(f)
            stride = max(int(round(1.0 / (FRAME_RATE_HZ * move.limits.dt))), 1)
            idx = np.unique(np.concatenate([np.arange(0, t["t"].size, stride), [t["t"].size - 1]]))
            xyz = np.column_stack([t["x"][idx], t["y"][idx], t["z"][idx]])
            clear, nearest = _nearest(move, xyz, names)
            moves.append({"move": move.name, "sequence": move.sequence, "safety_area": move.safety_area,
                          "t": _clean(t["t"][idx], 7), "x": _clean(xyz[:, 0], 6), "y": _clean(xyz[:, 1], 6),
                          "z": _clean(xyz[:, 2], 6), "v": _clean(t["v"][idx], 5), "clear": clear,
                          "nearest": nearest,
                          **(_arm_skeleton(cell, f, idx) if method == methods[0] and method != SIMULATED else {})})
        if moves:
            data["methods"][method] = moves
    if not data["methods"]:
        raise InputError("--method", ",".join(methods), f"no trajectories of it in {results}")
    return CycleScene(data)


def write_cycle_page(results: Path, out: Path | None = None, methods: tuple[str, ...] = (Method.OPTIMAL,)) -> Path:
    """cycle.html (default: in the results directory) for the methods given (the first one moves)."""
    target = Path(out) if out is not None else ResultsLayout(results).cycle_page
    check_outputs({"-o": target}, page=True)
    write_atomic(target, cycle_page(load_scene(results, methods)))
    return target
