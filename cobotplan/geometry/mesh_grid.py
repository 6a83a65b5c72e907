"""The search's distance to a mesh: a grid of exact signed distances, read trilinearly, minus its error bound.

A signed distance f is 1-Lipschitz. The trilinear read of its exact values at a cell's corners, at a point
x of the cell, is sum_i w_i f(c_i) >= f(x) - sum_i w_i |x - c_i| >= f(x) - (sqrt(3) / 2) h (Jensen: sum_i w_i
|x - c_i|^2 <= 3 h^2 / 4). So the read minus (sqrt(3) / 2) h never exceeds the true distance: a check point
clear on the grid is clear, and the check-point spacing argument (the true distance is 1-Lipschitz) holds.
Outside the grid the read is the distance to the mesh's bounding box, also a lower bound.

Grids are cached under the user's cache (~/.cache/cobotplan/mesh-grids), keyed by a hash of the mesh file's
bytes and every setting that changes the values.
"""
import hashlib
import io
import json
import math
import time
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from cobotplan.errors import InputError
from cobotplan.geometry.mesh import Mesh, bvh

GRID_VERSION = 1
PAD_M = 0.15                  # the grid reaches this far beyond the mesh's bounding box
MAX_NODES = 250_000           # the default spacing is the finest within this many nodes (2 MB: the reads stay in cache)
MAX_GIVEN_NODES = 16_000_000  # an explicit grid_m may go this far (128 MB)
MIN_SPACING_M = 0.002
BOTTOM_BULGE_M = 0.015        # how far the envelope's one-ball cover reaches below the envelope's bottom
CHUNK = 200_000               # points per libigl call (bounds the build's memory)
# the row a mesh shape gives the kernels (geometry._mesh_sdf): see header()
HEADER = 26


@dataclass(frozen=True, eq=False)
class DistanceGrid:
    origin: np.ndarray        # (3,) the first node [m]
    spacing_m: float
    dims: tuple[int, int, int]  # nodes per axis
    values: np.ndarray        # exact distances at the nodes, x slowest, z fastest [m]
    box: np.ndarray           # (2, 3) the mesh's bounding box [m]
    build_s: float            # how long the values took to compute
    cached: bool              # read from the cache, not built now
    bvh_nodes: np.ndarray = None      # the mesh's BVH (geometry.mesh.bvh) for the exact refinement
    bvh_triangles: np.ndarray = None

    @cached_property
    def block(self) -> np.ndarray:
        """What the kernels read: the values, the BVH's nodes, the triangles (header() gives the offsets)."""
        return np.ascontiguousarray(np.concatenate([self.values, self.bvh_nodes.ravel(), self.bvh_triangles.ravel()]))

    @property
    def bound_m(self) -> float:
        """How far a read may lie below the true distance [m]."""
        return math.sqrt(3.0) / 2.0 * self.spacing_m

    @property
    def nodes(self) -> int:
        return int(np.prod(self.dims))

    def header(self, growth: "Growth | None" = None, refine_below: float = -math.inf, offset: int = 0,
               closed: bool = True) -> tuple[float, ...]:
        """The row of geometry._mesh_sdf: offsets into block (plus offset), the grid, the growth, and where the
        read is refined to the exact distance (-inf: never, the grid's lower bound alone)."""
        g = growth or Growth()
        nodes = offset + self.values.size
        return (float(offset), *map(float, self.dims), *map(float, self.origin), self.spacing_m, self.bound_m,
                g.radius_m, *map(float, self.box.ravel()), g.z_from_m, g.z_to_m, float(g.count), refine_below,
                float(nodes), float(len(self.bvh_nodes)), float(nodes + self.bvh_nodes.size), 1.0 if closed else 0.0,
                g.cap_z_m, g.cap_radius_m)


@dataclass(frozen=True)
class Growth:
    """A mesh grown by two covers of the tool's envelope (a vertical cylinder): balls of radius_m centred on
    `count` points from z + z_from_m to z + z_to_m, and one ball of cap_radius_m at z + cap_z_m (0: none). Each
    holds the cylinder, so the cylinder is as clear as the clearer of the two; the default: the mesh itself."""

    radius_m: float = 0.0
    z_from_m: float = 0.0
    z_to_m: float = 0.0
    count: int = 1
    cap_z_m: float = 0.0
    cap_radius_m: float = 0.0

    @staticmethod
    def of_cylinder(radius_m: float, below_m: float, above_m: float) -> "Growth":
        """The axis's balls, no more than radius_m apart (each of radius hypot(radius_m, half the spacing)): tight
        sideways, but they bulge below the cylinder's bottom by their radius. The one ball: centred high enough
        over the bottom that it bulges below it by only BOTTOM_BULGE_M (tight over a part the tool passes
        above), and at least half-way up, so that it holds the top too."""
        length = below_m + above_m
        count = int(math.ceil(length / radius_m)) + 1 if radius_m > 0 else 2
        count = min(max(count, 2), 16)
        bulge = min(BOTTOM_BULGE_M, 0.5 * radius_m)
        height = max(0.5 * length, (radius_m ** 2 - bulge ** 2) / (2.0 * bulge)) if radius_m > 0 else 0.5 * length
        return Growth(math.hypot(radius_m, 0.5 * length / (count - 1)), -below_m, above_m, count,
                      -below_m + height, math.hypot(radius_m, height))

    def covers(self) -> list[tuple[np.ndarray, float]]:
        """Each cover: its balls' heights over the point, and their radius."""
        out = [(self.offsets(), self.radius_m)]
        if self.cap_radius_m > 0:
            out.append((np.array([self.cap_z_m]), self.cap_radius_m))
        return out

    def offsets(self) -> np.ndarray:
        return np.linspace(self.z_from_m, self.z_to_m, self.count) if self.count > 1 else np.array([self.z_from_m])


def spacing(mesh: Mesh, grid_m: float | None, field: str) -> float:
    lo, hi = mesh.bounds
    extent = hi - lo + 2 * PAD_M
    if grid_m is None:
        return max(MIN_SPACING_M, float(np.prod(extent) / MAX_NODES) ** (1 / 3) * 1.001)
    nodes = float(np.prod(np.floor(extent / grid_m) + 2))
    if nodes > MAX_GIVEN_NODES:
        raise InputError(f"{field}.grid_m", grid_m, f"needs {nodes:.3g} grid nodes for this mesh: more than "
                                                    f"{MAX_GIVEN_NODES:.3g}")
    return float(grid_m)


def _key(mesh: Mesh, h: float, cfg) -> str:
    settings = {"version": GRID_VERSION, "mesh": mesh.sha256, "unit": cfg.unit, "scale": float(cfg.scale),
                "xyz": list(map(float, cfg.pose.xyz)), "rpy": list(map(float, cfg.pose.rpy)),
                "closed": bool(cfg.closed), "spacing": h, "pad": PAD_M}
    return hashlib.sha256(json.dumps(settings, sort_keys=True).encode()).hexdigest()[:24]


def cache_dir():
    from cobotplan._kernel_cache import user_cache_root

    return user_cache_root() / "mesh-grids"


def distance_grid(mesh: Mesh, cfg, field: str) -> DistanceGrid:
    """The mesh's grid: from the cache when its file and settings are unchanged, else built and cached."""
    h = spacing(mesh, cfg.grid_m, field)
    nodes, triangles = bvh(mesh)
    path = cache_dir() / f"{_key(mesh, h, cfg)}.npz"
    try:
        with np.load(path) as z:
            return DistanceGrid(z["origin"], float(z["spacing"]), tuple(int(d) for d in z["dims"]),
                                np.ascontiguousarray(z["values"]), z["box"], float(z["build_s"]), True, nodes,
                                triangles)
    except (OSError, KeyError, ValueError):
        pass   # not cached (or a broken file): build it
    grid = replace(build(mesh, h), bvh_nodes=nodes, bvh_triangles=triangles)
    buffer = io.BytesIO()
    np.savez(buffer, origin=grid.origin, spacing=grid.spacing_m, dims=np.array(grid.dims), values=grid.values,
             box=grid.box, build_s=grid.build_s)
    from cobotplan._kernel_cache import store

    store(path, buffer.getvalue())
    return grid


def build(mesh: Mesh, h: float) -> DistanceGrid:
    started = time.perf_counter()
    lo, hi = mesh.bounds
    origin = lo - PAD_M
    dims = tuple(int(d) for d in np.floor((hi + PAD_M - origin) / h).astype(int) + 2)
    axes = [origin[d] + h * np.arange(dims[d]) for d in range(3)]
    values = np.empty(int(np.prod(dims)))
    gx, gy, gz = np.meshgrid(*axes, indexing="ij")
    pts = np.column_stack([gx.ravel(), gy.ravel(), gz.ravel()])
    for first in range(0, len(pts), CHUNK):
        values[first:first + CHUNK] = mesh.distance(pts[first:first + CHUNK])
    return DistanceGrid(origin, h, dims, values, mesh.bounds, time.perf_counter() - started, False)
