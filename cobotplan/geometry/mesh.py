"""Mesh keep-outs (STL, OBJ, PLY): read and checked with trimesh, exact distances with libigl.

The search reads a precomputed grid of exact signed distances (geometry.mesh_grid); everything that checks
a written trajectory calls `Mesh.distance`, the exact distance to the triangles (libigl's BVH).
"""
import hashlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cobotplan.errors import InputError

SUFFIXES = (".stl", ".obj", ".ply")
MAX_MESH_BYTES = 256 << 20       # larger is not a part of a cell (a scan, a whole plant)
MAX_TRIANGLES = 2_000_000
UNITS = {"m": 1.0, "mm": 1e-3}


@dataclass(frozen=True, eq=False)
class Mesh:
    """A mesh posed in the cell [m]; closed: a solid (negative inside), else a thin surface (unsigned)."""

    file: Path
    vertices: np.ndarray           # (n, 3) [m], in the cell's frame
    faces: np.ndarray              # (m, 3) int64
    closed: bool
    sha256: str                    # of the file's bytes
    open_edges: int                # edges with one face
    watertight: bool

    @property
    def triangles(self) -> int:
        return int(self.faces.shape[0])

    @property
    def bounds(self) -> np.ndarray:
        """(2, 3): lowest and highest corner of its bounding box [m]."""
        return np.vstack([self.vertices.min(axis=0), self.vertices.max(axis=0)])

    def distance(self, points: np.ndarray) -> np.ndarray:
        """The exact distance of each point to the triangles [m]: signed (negative inside) for a solid."""
        import igl

        pts = np.ascontiguousarray(np.atleast_2d(points), dtype=float)
        if pts.shape[0] == 0:
            return np.zeros(0)
        kind = igl.SIGNED_DISTANCE_TYPE_WINDING_NUMBER if self.closed else igl.SIGNED_DISTANCE_TYPE_UNSIGNED
        return np.asarray(igl.signed_distance(pts, self.vertices, self.faces, kind)[0], dtype=float)


def rotation_rpy(rpy) -> np.ndarray:
    """The URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = (float(a) for a in rpy)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def mesh_path(file: str, cell_dir: Path | None, field: str) -> Path:
    """The mesh file, which must lie inside the cell's folder (a cell cannot read files beside it)."""
    base = (cell_dir or Path.cwd()).resolve()
    path = (base / Path(file).expanduser()).resolve()
    if not path.is_relative_to(base):
        raise InputError(f"{field}.file", file, f"is outside the cell's folder {base}")
    if path.suffix.lower() not in SUFFIXES:
        raise InputError(f"{field}.file", file, f"must be one of {', '.join(SUFFIXES)}")
    if not path.is_file():
        raise InputError(f"{field}.file", file, "no such file")
    return path


def load_mesh(cfg, cell_dir: Path | None, field: str, max_coordinate_m: float) -> Mesh:
    """Read cfg.file (a MeshConfig), scale it to metres and pose it; refuse what has no usable surface or
    reaches beyond max_coordinate_m from the origin (a unit error)."""
    path = mesh_path(cfg.file, cell_dir, field)
    try:
        if path.stat().st_size > MAX_MESH_BYTES:
            raise InputError(f"{field}.file", cfg.file, f"larger than {MAX_MESH_BYTES >> 20} MiB")
        data = path.read_bytes()
    except OSError as exc:
        raise InputError(f"{field}.file", cfg.file, f"cannot be read ({exc.strerror or exc})") from None
    tri = _parse(data, path, cfg.file, field)
    if len(tri.faces) == 0 or len(tri.vertices) < 3:
        raise InputError(f"{field}.file", cfg.file, "has no triangles")
    if len(tri.faces) > MAX_TRIANGLES:
        raise InputError(f"{field}.file", cfg.file, f"has {len(tri.faces)} triangles: more than {MAX_TRIANGLES} "
                                                    "(decimate it in CAD)")
    import trimesh.repair   # (networkx) one orientation throughout: the search's winding numbers count on it

    trimesh.repair.fix_winding(tri)
    vertices = np.asarray(tri.vertices, dtype=float)
    faces = np.asarray(tri.faces, dtype=np.int64)
    if not np.all(np.isfinite(vertices)):
        raise InputError(f"{field}.file", cfg.file, "has vertices that are not finite numbers")
    vertices = vertices * UNITS[cfg.unit] * float(cfg.scale)
    vertices = vertices @ rotation_rpy(cfg.pose.rpy).T + np.asarray(cfg.pose.xyz, float)
    far = float(np.max(np.abs(vertices)))
    if far > max_coordinate_m:
        raise InputError(f"{field}.file", cfg.file, f"reaches {far:.4g} m from the origin after unit "
                                                    f"'{cfg.unit}' and scale: more than {max_coordinate_m:g} m "
                                                    "(is the unit mm?)")
    extent = vertices.max(axis=0) - vertices.min(axis=0)
    if float(np.max(extent)) <= 0.0:
        raise InputError(f"{field}.file", cfg.file, "is a single point")
    counts = _edge_counts(faces)
    open_edges = int(np.sum(counts == 1))
    shared = int(np.sum(counts > 2))
    if shared:
        raise InputError(f"{field}.file", cfg.file, f"is not manifold: {shared} edges belong to more than two "
                                                    "triangles")
    if cfg.closed and open_edges:
        raise InputError(f"{field}.file", cfg.file, f"is not watertight: {open_edges} open edges (it has no inside; "
                                                    "set closed: false to keep out of it as a thin surface)")
    return Mesh(path, np.ascontiguousarray(vertices), np.ascontiguousarray(faces), bool(cfg.closed),
                hashlib.sha256(data).hexdigest(), open_edges, open_edges == 0)


def _parse(data: bytes, path: Path, name: str, field: str):
    import io

    import trimesh

    try:
        loaded = trimesh.load(io.BytesIO(data), file_type=path.suffix.lower()[1:], force="mesh", process=True)
    except Exception as exc:   # trimesh raises many kinds on a broken file; each is one line here
        raise InputError(f"{field}.file", name, f"cannot be read as {path.suffix[1:].upper()} "
                                                f"({type(exc).__name__}: {exc})") from None
    if not isinstance(loaded, trimesh.Trimesh):
        raise InputError(f"{field}.file", name, "holds no triangle mesh")
    loaded.remove_unreferenced_vertices()
    loaded.update_faces(loaded.nondegenerate_faces())
    return loaded


def _edge_counts(faces: np.ndarray) -> np.ndarray:
    """How many triangles share each undirected edge."""
    edges = np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    return counts


LEAF_TRIANGLES = 4


def bvh(mesh: Mesh) -> tuple[np.ndarray, np.ndarray]:
    """The mesh's bounding-volume hierarchy for the compiled exact distance (geometry._mesh_sdf), in pre-order
    (a node's first child follows it): nodes (k, 9) as lo xyz, hi xyz, the node after its subtree, its first
    triangle and its triangle count (0: not a leaf); and the triangles (m, 9) in the leaves' order. Median
    splits on the longest axis of the triangles' centres."""
    tris = mesh.vertices[mesh.faces]                       # (m, 3, 3)
    lo_t, hi_t, centre = tris.min(axis=1), tris.max(axis=1), tris.mean(axis=1)
    order = np.arange(len(tris))
    nodes: list[list[float]] = []

    def build(a: int, b: int) -> None:
        idx = order[a:b]
        node = [*lo_t[idx].min(axis=0), *hi_t[idx].max(axis=0), 0.0, float(a), float(b - a)]
        nodes.append(node)
        if b - a > LEAF_TRIANGLES:
            c = centre[idx]
            axis = int(np.argmax(c.max(axis=0) - c.min(axis=0)))
            half = (b - a) // 2
            order[a:b] = idx[np.argpartition(c[:, axis], half)]
            node[8] = 0.0
            build(a, a + half)
            build(a + half, b)
        node[6] = float(len(nodes))

    build(0, len(tris))
    return np.array(nodes, dtype=float), tris[order].reshape(-1, 9)
