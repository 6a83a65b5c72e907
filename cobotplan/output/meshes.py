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


def decimated(vertices: np.ndarray, faces: np.ndarray, budget: int) -> tuple[np.ndarray, np.ndarray]:
    if len(faces) <= budget:
        return vertices, faces
    import fast_simplification

    v, f = fast_simplification.simplify(np.asarray(vertices, np.float32), np.asarray(faces, np.int32),
                                        target_reduction=1.0 - budget / len(faces))[:2]
    return np.asarray(v, float), np.asarray(f, np.int64)
