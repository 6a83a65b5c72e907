"""`cobotplan check`: validate cells without optimising, and say what each move faces."""
import numpy as np

from cobotplan.model.cell import Cell
from cobotplan.output.summary import CellCheck, CheckedMesh, CheckedMove

SAMPLES_PER_M = 20_000  # 0.05 mm between samples: finer than any clearance margin


def _polyline(route: np.ndarray) -> np.ndarray:
    pts = [route[:1]]
    for a, b in zip(route[:-1], route[1:]):
        n = max(2, int(np.linalg.norm(b - a) * SAMPLES_PER_M))
        pts.append(a + np.linspace(0, 1, n)[1:, None] * (b - a))
    return np.vstack(pts)


def _blocking(move, points: np.ndarray) -> list[str]:
    d = move.keepouts.min_distances(points)
    return [s.name for s, di in zip(move.keepouts.shapes, d) if di < s.margin - 1e-12]


def check_cell(cell: Cell) -> CellCheck:
    from cobotplan.arm.poses import start_pose
    from cobotplan.planning.arm.motion import start_pose_blocked

    moves = []
    for m in cell.moves:
        straight = np.vstack([m.start, m.end])
        route = m.route
        # the first move of a sequence always starts in its start point's pose (arm.poses.start_pose)
        arm = {} if m.arm is None else {
            "arm_start_pose_blocked": start_pose_blocked(m),
            "arm_start_pose_from_home": start_pose(m.arm, m.start, m.keepouts.shapes).from_home}
        moves.append(CheckedMove(
            move=m.name, sequence=m.sequence, safety_area=m.safety_area,
            straight_length_m=float(np.linalg.norm(m.end - m.start)),
            straight_blocked_by=_blocking(m, _polyline(straight)),
            waypoints=int(m.waypoints.shape[0]),
            manual_length_m=float(np.linalg.norm(np.diff(route, axis=0), axis=1).sum()),
            manual_blocked_by=_blocking(m, _polyline(route)), **arm))
    return CellCheck(cell=cell.name, cell_hash=cell.fingerprint(), moves=moves, meshes=checked_meshes(cell))


def checked_meshes(cell: Cell) -> list[CheckedMesh]:
    out = []
    for s in cell.obstacles + cell.safety_areas:
        if s.solid is None:
            continue
        mesh, grid = s.solid.mesh, s.solid.grid
        out.append(CheckedMesh(name=s.name, file=str(mesh.file), triangles=mesh.triangles,
                               bounds_m=mesh.bounds.round(6).tolist(), watertight=mesh.watertight,
                               open_edges=mesh.open_edges, grid_nodes=list(grid.dims),
                               grid_spacing_m=round(grid.spacing_m, 6), grid_bound_m=round(grid.bound_m, 6),
                               grid_build_s=round(grid.build_s, 3), grid_cached=grid.cached))
    return out
