"""Triangle meshes of the cell's shapes, for the cycle page (plotly mesh3d: x, y, z, i, j, k)."""
import numpy as np

from cobotplan.geometry.kinds import ShapeKind

SEGMENTS = 24  # around a cylinder or a sphere


def _box(lo, hi) -> tuple[np.ndarray, np.ndarray]:
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = np.array([[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0],
                  [x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]])
    f = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
                  [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]])
    return v, f


def _cylinder(cx, cy, r, z0, z1) -> tuple[np.ndarray, np.ndarray]:
    a = np.linspace(0.0, 2 * np.pi, SEGMENTS, endpoint=False)
    ring = np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)])
    v = np.vstack([np.column_stack([ring, np.full(SEGMENTS, z0)]), np.column_stack([ring, np.full(SEGMENTS, z1)]),
                   [[cx, cy, z0], [cx, cy, z1]]])
    n = SEGMENTS
    faces = []
    for k in range(n):
        m = (k + 1) % n
        faces += [[k, m, n + m], [k, n + m, n + k], [2 * n, m, k], [2 * n + 1, n + k, n + m]]
    return v, np.array(faces)


def _sphere(cx, cy, cz, r) -> tuple[np.ndarray, np.ndarray]:
    rings = SEGMENTS // 2
    theta = np.linspace(0.0, np.pi, rings + 1)
    phi = np.linspace(0.0, 2 * np.pi, SEGMENTS, endpoint=False)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    v = np.column_stack([cx + r * (np.sin(t) * np.cos(p)).ravel(), cy + r * (np.sin(t) * np.sin(p)).ravel(),
                         cz + r * np.cos(t).ravel()])
    faces = []
    for i in range(rings):
        for k in range(SEGMENTS):
            a, b = i * SEGMENTS + k, i * SEGMENTS + (k + 1) % SEGMENTS
            faces += [[a, b, b + SEGMENTS], [a, b + SEGMENTS, a + SEGMENTS]]
    return v, np.array(faces)


def shape_mesh(kind: ShapeKind, params) -> tuple[np.ndarray, np.ndarray] | None:
    """Vertices (n, 3) and triangles (m, 3) of a shape; None for the robot's reach (drawn as nothing)."""
    p = list(params)
    if kind is ShapeKind.BOX:
        return _box(p[0:3], p[3:6])
    if kind is ShapeKind.CYLINDER:
        return _cylinder(*p[0:5])
    if kind is ShapeKind.SPHERE:
        return _sphere(*p[0:4])
    return None


# a drawn mesh keeps at most this many triangles: the page stays a few MB however fine the CAD export
DRAWN_TRIANGLES = 4000


def drawn_mesh(shape) -> tuple[np.ndarray, np.ndarray] | None:
    """A shape's triangles for a page or a figure: a mesh's decimated to DRAWN_TRIANGLES (fast-simplification's
    quadric decimation), every other shape as shape_mesh draws it."""
    if shape.solid is None:
        return shape_mesh(shape.kind, shape.params)
    return decimated(shape.solid.mesh.vertices, shape.solid.mesh.faces, DRAWN_TRIANGLES)


SMALL_PART = 12   # triangles: a box; a part this small is drawn as it is


def decimated(vertices: np.ndarray, faces: np.ndarray, budget: int) -> tuple[np.ndarray, np.ndarray]:
    """At most `budget` triangles of the same parts (more only where small parts alone exceed it), for drawing.
    Each connected part gets its share:
    fast-simplification's quadric decimation where it reaches the share, else (it leaves a finely tessellated
    cylinder's fans as they are) the part's vertices clustered on a grid just coarse enough. A part already
    within its share is kept as it is, so no small part vanishes."""
    vertices, faces = np.asarray(vertices, float), np.asarray(faces, np.int64)
    if len(faces) <= budget:
        return vertices, faces
    import trimesh

    parts = trimesh.Trimesh(vertices, faces, process=False).split(only_watertight=False)
    small = sum(len(p.faces) for p in parts if len(p.faces) <= SMALL_PART)
    left, big = max(budget - small, SMALL_PART), len(faces) - small
    out_v, out_f, offset = [], [], 0
    for part in parts:
        share = len(part.faces) if len(part.faces) <= SMALL_PART else max(4, int(left * len(part.faces) / big))
        v, f = _reduced(np.asarray(part.vertices, float), np.asarray(part.faces, np.int64), share)
        out_v.append(v)
        out_f.append(f + offset)
        offset += len(v)
    return np.vstack(out_v), np.vstack(out_f)


def _reduced(v: np.ndarray, f: np.ndarray, share: int) -> tuple[np.ndarray, np.ndarray]:
    if len(f) <= share:
        return v, f
    import fast_simplification

    sv, sf = fast_simplification.simplify(v, f, target_reduction=1.0 - share / len(f))[:2]
    if 0 < len(sf) <= 1.5 * share:
        return np.asarray(sv, float), np.asarray(sf, np.int64)
    extent = float(np.max(v.max(axis=0) - v.min(axis=0)))
    fine, coarse = extent / 4096.0, extent / 2.0    # too many triangles, and few enough
    best = _clustered(v, f, coarse)
    for _ in range(16):   # the finest clustering cell within the share, bisected in log scale
        cell = float(np.sqrt(fine * coarse))
        cv, cf = _clustered(v, f, cell)
        if len(cf) > share:
            fine = cell
        else:
            coarse, best = cell, (cv, cf)
    return best


def _clustered(v: np.ndarray, f: np.ndarray, cell: float) -> tuple[np.ndarray, np.ndarray]:
    """Vertices snapped to a grid of `cell` [m], each cluster at its mean; triangles that collapse dropped."""
    keys = np.floor((v - v.min(axis=0)) / cell).astype(np.int64)
    _, cluster, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    cluster = cluster.ravel()
    centre = np.zeros((len(counts), 3))
    np.add.at(centre, cluster, v)
    centre /= counts[:, None]
    g = cluster[f]
    kept = (g[:, 0] != g[:, 1]) & (g[:, 1] != g[:, 2]) & (g[:, 0] != g[:, 2])
    return centre, g[kept]
