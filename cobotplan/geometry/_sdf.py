"""Compiled signed distances (negative inside) and the constraint violation of Algorithm 1."""
import math

import numpy as np

from cobotplan._jit import njit
from cobotplan.geometry.kinds import ShapeKind

SPHERE, BOX = int(ShapeKind.SPHERE), int(ShapeKind.BOX)
CYLINDER, REACH = int(ShapeKind.CYLINDER), int(ShapeKind.REACH)
MESH = int(ShapeKind.MESH)


@njit(cache=True)
def _mesh_distance(prm, grid, x, y, z):
    """A lower bound of a mesh's signed distance (geometry.mesh_grid), grown by balls of radius prm[9] on a
    vertical segment of prm[18] points from z + prm[16] to z + prm[17] (one point, radius 0: the mesh)."""
    count = int(prm[18])
    if count <= 1:
        return _mesh_read(prm, grid, x, y, z + prm[16])
    step = (prm[17] - prm[16]) / (count - 1)
    least = math.inf
    for i in range(count):
        least = min(least, _mesh_read(prm, grid, x, y, z + prm[16] + i * step))
    return least


@njit(cache=True)
def _mesh_read(prm, grid, x, y, z):
    """The grid's trilinear read minus its error bound and the inflation, or outside the grid the distance to
    the mesh's bounding box minus the inflation."""
    nx, ny, nz = int(prm[1]), int(prm[2]), int(prm[3])
    h = prm[7]
    fx, fy, fz = (x - prm[4]) / h, (y - prm[5]) / h, (z - prm[6]) / h
    if fx < 0.0 or fy < 0.0 or fz < 0.0 or fx > nx - 1 or fy > ny - 1 or fz > nz - 1:
        gx = max(0.0, max(prm[10] - x, x - prm[13]))
        gy = max(0.0, max(prm[11] - y, y - prm[14]))
        gz = max(0.0, max(prm[12] - z, z - prm[15]))
        return math.sqrt(gx * gx + gy * gy + gz * gz) - prm[9]
    i, j, k = min(int(fx), nx - 2), min(int(fy), ny - 2), min(int(fz), nz - 2)
    tx, ty, tz = fx - i, fy - j, fz - k
    sx, sy = ny * nz, nz
    b = int(prm[0]) + i * sx + j * sy + k
    c00 = grid[b] + (grid[b + sx] - grid[b]) * tx
    c01 = grid[b + 1] + (grid[b + sx + 1] - grid[b + 1]) * tx
    c10 = grid[b + sy] + (grid[b + sx + sy] - grid[b + sy]) * tx
    c11 = grid[b + sy + 1] + (grid[b + sx + sy + 1] - grid[b + sy + 1]) * tx
    c0 = c00 + (c10 - c00) * ty
    c1 = c01 + (c11 - c01) * ty
    return c0 + (c1 - c0) * tz - prm[8]


@njit(cache=True)
def signed_distance(kind, prm, grid, x, y, z):
    if kind == SPHERE:
        return math.sqrt((x - prm[0]) ** 2 + (y - prm[1]) ** 2 + (z - prm[2]) ** 2) - prm[3]
    if kind == BOX:
        qx = max(prm[0] - x, x - prm[3])
        qy = max(prm[1] - y, y - prm[4])
        qz = max(prm[2] - z, z - prm[5])
        out = math.sqrt(max(qx, 0.0) ** 2 + max(qy, 0.0) ** 2 + max(qz, 0.0) ** 2)
        return out + min(max(qx, max(qy, qz)), 0.0)
    if kind == CYLINDER:  # vertical: cx, cy, r, z_min, z_max
        dr = math.sqrt((x - prm[0]) ** 2 + (y - prm[1]) ** 2) - prm[2]
        dz = max(prm[3] - z, z - prm[4])
        out = math.sqrt(max(dr, 0.0) ** 2 + max(dz, 0.0) ** 2)
        return out + min(max(dr, dz), 0.0)
    if kind == MESH:
        return _mesh_distance(prm, grid, x, y, z)
    # REACH: inside a sphere of radius r around the base; positive while reachable
    return prm[3] - math.sqrt((x - prm[0]) ** 2 + (y - prm[1]) ** 2 + (z - prm[2]) ** 2)


@njit(cache=True)
def _box_gap(lo, hi, b0, b1, b2, b3, b4, b5):
    """Distance between the box [lo, hi] and the box (b0, b1, b2)-(b3, b4, b5); 0 if they overlap."""
    gx = max(0.0, max(b0 - hi[0], lo[0] - b3))
    gy = max(0.0, max(b1 - hi[1], lo[1] - b4))
    gz = max(0.0, max(b2 - hi[2], lo[2] - b5))
    return math.sqrt(gx * gx + gy * gy + gz * gz)


@njit(cache=True)
def _may_violate(kind, prm, margin, lo, hi):
    """Conservative: could any point of the box [lo, hi] lie within margin of the shape? (<=: with a zero
    margin, a point inside the shape's bounding box has gap 0 and must not be skipped)"""
    if kind == SPHERE:
        r = prm[3]
        return _box_gap(lo, hi, prm[0], prm[1], prm[2], prm[0], prm[1], prm[2]) <= r + margin
    if kind == BOX:
        return _box_gap(lo, hi, prm[0], prm[1], prm[2], prm[3], prm[4], prm[5]) <= margin
    if kind == CYLINDER:
        r = prm[2]
        return _box_gap(lo, hi, prm[0] - r, prm[1] - r, prm[3], prm[0] + r, prm[1] + r, prm[4]) <= margin
    if kind == MESH:   # no read is above the distance to the mesh's bounding box minus the inflation
        return _box_gap(lo, hi, prm[10], prm[11], prm[12] - prm[17], prm[13], prm[14], prm[15] - prm[16]) <= \
            margin + prm[9]
    # REACH: the box's farthest corner from the base decides
    fx = max(abs(lo[0] - prm[0]), abs(hi[0] - prm[0]))
    fy = max(abs(lo[1] - prm[1]), abs(hi[1] - prm[1]))
    fz = max(abs(lo[2] - prm[2]), abs(hi[2] - prm[2]))
    return math.sqrt(fx * fx + fy * fy + fz * fz) > prm[3] - margin


@njit(cache=True)
def violation(points, kinds, params, grid, margins):
    """Sum over points and shapes of how deep each point is inside margin: 0 iff all clear.

    Shapes that cannot reach the points' bounding box are skipped (exactly: they add 0).
    """
    n = points.shape[0]
    lo = np.empty(3)
    hi = np.empty(3)
    for d in range(3):
        lo[d] = hi[d] = points[0, d]
    for i in range(1, n):
        for d in range(3):
            lo[d] = min(lo[d], points[i, d])
            hi[d] = max(hi[d], points[i, d])
    total = 0.0
    for k in range(kinds.shape[0]):
        kind, prm, margin = kinds[k], params[k], margins[k]
        if not _may_violate(kind, prm, margin, lo, hi):
            continue
        for i in range(n):
            d = margin - signed_distance(kind, prm, grid, points[i, 0], points[i, 1], points[i, 2])
            if d > 0.0:
                total += d
    return total


@njit(cache=True)
def min_distances(points, kinds, params, grid):
    """Per shape, the smallest signed distance over the points."""
    res = [math.inf for _ in range(kinds.shape[0])]
    for k in range(kinds.shape[0]):
        for i in range(points.shape[0]):
            d = signed_distance(kinds[k], params[k], grid, points[i, 0], points[i, 1], points[i, 2])
            if d < res[k]:
                res[k] = d
    return res


@njit(cache=True)
def point_clearance(points, kinds, params, grid, margins):
    """Per point: the smallest signed distance minus margin over the shapes (>= 0: clear) [m]."""
    out = np.full(points.shape[0], np.inf)
    for i in range(points.shape[0]):
        for k in range(kinds.shape[0]):
            c = signed_distance(kinds[k], params[k], grid, points[i, 0], points[i, 1], points[i, 2]) - margins[k]
            if c < out[i]:
                out[i] = c
    return out
