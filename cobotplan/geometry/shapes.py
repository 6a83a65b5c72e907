"""Keep-out shapes of a cell, packed for the compiled kernels."""
from dataclasses import dataclass

import numpy as np

from cobotplan.geometry.kinds import Role, ShapeKind

__all__ = ["KeepOuts", "MeshSolid", "Role", "Shape", "ShapeKind"]

# the widest row a shape gives the kernels: a mesh's grid header (geometry.mesh_grid.HEADER)
PARAM_WIDTH = 26
_NO_GRID = np.zeros(0)
# the search refines a mesh read to the exact distance where the grid's bound is at most margin + 2 b + this: the
# check points' Lipschitz inflation and the arm sweep's pad stay within it at the final check-point spacing
REFINE_SLACK_M = 0.02


def _sdf():
    """The compiled signed distances, loaded (with numba) on first use."""
    from cobotplan.geometry import _sdf as kernels

    return kernels


@dataclass(frozen=True, eq=False)
class MeshSolid:
    """A mesh shape's triangles (exact distances) and grid (the search's), grown by inflation_m."""

    mesh: object            # geometry.mesh.Mesh
    grid: object            # geometry.mesh_grid.DistanceGrid
    growth: object = None   # geometry.mesh_grid.Growth (None: the mesh itself)

    def row(self, refine_below: float = -np.inf, offset: int = 0) -> tuple[float, ...]:
        """The kernels' row (geometry._mesh_sdf); refine_below -inf: the grid's lower bound alone."""
        return self.grid.header(self.growth, refine_below, offset, self.mesh.closed)

    def exact(self, points: np.ndarray) -> np.ndarray:
        """The exact distance of the grown mesh's balls (the clearer of the tool envelope's covers) [m]."""
        if self.growth is None:
            return self.mesh.distance(points)
        pts = np.atleast_2d(points)
        best = np.full(len(pts), -np.inf)
        for offsets, radius in self.growth.covers():   # the clearer cover
            shifted = (pts[:, None, :] + np.array([[0.0, 0.0, dz] for dz in offsets])[None]).reshape(-1, 3)
            d = self.mesh.distance(shifted).reshape(len(pts), len(offsets)).min(axis=1) - radius
            best = np.maximum(best, d)
        return best


@dataclass(frozen=True)
class Shape:
    name: str
    kind: ShapeKind
    params: tuple[float, ...]   # sphere: cx cy cz r; box: min xyz, max xyz; cylinder: cx cy r z_min z_max;
                                # mesh: its grid's header (geometry.mesh_grid.DistanceGrid.header)
    margin: float               # the smallest allowed signed distance [m]
    role: Role
    # a safety area's speed rule beside the coworker (safety.iso15066.CollaborationRule; the layer above this)
    collaboration: object | None = None
    solid: MeshSolid | None = None   # a mesh's triangles and grid

    def signed_distance(self, points: np.ndarray, exact: bool = True) -> np.ndarray:
        """Per point [m]; a mesh's exact distance, or with exact=False the search's lower bound from its grid."""
        pts = np.atleast_2d(points)
        if self.solid is not None and exact:
            return self.solid.exact(pts)
        prm = np.zeros(PARAM_WIDTH)
        prm[: len(self.params)] = self.params
        grid = self.solid.grid.block if self.solid is not None else _NO_GRID
        return np.array([_sdf().signed_distance(int(self.kind), prm, grid, *p) for p in pts])


@dataclass(frozen=True)
class KeepOuts:
    """Every constraint of one move: obstacles, the robot, the active safety area.

    The kernels' arrays (kinds, params, grid, margins) read meshes through their grids: the search's lower
    bound. `exact=True` (every check of a written trajectory) takes the meshes' exact distances instead.
    """

    shapes: tuple[Shape, ...]

    def __post_init__(self):
        params = np.zeros((len(self.shapes), PARAM_WIDTH))
        grids, offsets, size = [], {}, 0
        for i, s in enumerate(self.shapes):
            params[i, : len(s.params)] = s.params
            if s.solid is not None:
                grid = s.solid.grid
                key = id(grid)
                if key not in offsets:   # a mesh and its tool-envelope copy share one grid
                    offsets[key] = size
                    grids.append(grid.block)
                    size += grid.block.size
                # the search's reads near the margin are the exact distance (geometry._mesh_sdf)
                growth = s.solid.growth.radius_m if s.solid.growth is not None else 0.0
                params[i] = s.solid.row(s.margin + growth + 2 * grid.bound_m + REFINE_SLACK_M, offsets[key])
        # one mesh (a zone's KeepOuts((area,)), most cells): its block as it is, not a copy of megabytes
        grid = grids[0] if len(grids) == 1 else np.ascontiguousarray(np.concatenate(grids)) if grids else _NO_GRID
        object.__setattr__(self, "kinds", np.array([int(s.kind) for s in self.shapes], dtype=np.int64))
        object.__setattr__(self, "params", params)
        object.__setattr__(self, "grid", grid)
        object.__setattr__(self, "margins", np.array([s.margin for s in self.shapes], dtype=float))
        object.__setattr__(self, "meshes", tuple(i for i, s in enumerate(self.shapes) if s.solid is not None))

    def violation(self, points: np.ndarray) -> float:
        return float(_sdf().violation(np.ascontiguousarray(points, dtype=float), self.kinds, self.params, self.grid,
                                      self.margins))

    def clearance(self, points: np.ndarray, exact: bool = False) -> np.ndarray:
        """Per point: the smallest signed distance minus margin over the shapes (>= 0: clear) [m]; meshes
        through their grids (a lower bound), or with exact=True their triangles."""
        pts = np.ascontiguousarray(np.atleast_2d(points), dtype=float)
        if not self.shapes:
            return np.full(pts.shape[0], np.inf)
        if not (exact and self.meshes):
            return _sdf().point_clearance(pts, self.kinds, self.params, self.grid, self.margins)
        return np.min(self._distances(pts, True) - self.margins, axis=1)

    def clear(self, points: np.ndarray, extra_m: float = 0.0, exact: bool = False) -> np.ndarray:
        """Per point: clear of every shape by its margin plus extra_m."""
        return self.clearance(points, exact) >= extra_m

    def min_distances(self, points: np.ndarray, exact: bool = True) -> np.ndarray:
        """Per shape, the smallest signed distance to it over the points [m] (meshes exact unless exact=False:
        the grid's lower bound)."""
        if not self.shapes:
            return np.zeros(0)
        pts = np.ascontiguousarray(np.atleast_2d(points), dtype=float)
        if not (exact and self.meshes):
            return np.array(_sdf().min_distances(pts, self.kinds, self.params, self.grid))
        return np.min(self._distances(pts, True), axis=0)

    def _distances(self, pts: np.ndarray, exact: bool) -> np.ndarray:
        """(points, shapes) signed distances [m]."""
        out = np.empty((pts.shape[0], len(self.shapes)))
        for i, s in enumerate(self.shapes):
            if s.solid is not None and exact:
                out[:, i] = s.solid.exact(pts)
            else:
                out[:, i] = _sdf().point_clearance(pts, self.kinds[i:i + 1], self.params[i:i + 1], self.grid,
                                                   np.zeros(1))
        return out

    def clearance_report(self, points: np.ndarray) -> list[dict]:
        d = self.min_distances(points)
        return [
            {"name": s.name, "role": s.role.name.lower(), "min_distance_m": float(di), "margin_m": s.margin,
             "ok": bool(di >= s.margin - 1e-9)}
            for s, di in zip(self.shapes, d)
        ]
