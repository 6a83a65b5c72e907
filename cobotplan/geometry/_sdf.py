"""Compiled signed distances (negative inside) and the constraint violation of Algorithm 1."""
import math

import numpy as np

from cobotplan._jit import njit
from cobotplan.geometry._mesh_sdf import mesh_depth, mesh_distance
from cobotplan.geometry.kinds import ShapeKind

SPHERE, BOX = int(ShapeKind.SPHERE), int(ShapeKind.BOX)
CYLINDER, REACH = int(ShapeKind.CYLINDER), int(ShapeKind.REACH)
MESH = int(ShapeKind.MESH)


@njit(cache=True)
def signed_distance(kind, prm, grid, x, y, z):
    if kind == MESH:
        return mesh_distance(prm, grid, x, y, z)
    return primitive_distance(kind, prm, x, y, z)


@njit(cache=True)
def primitive_distance(kind, prm, x, y, z):
    """Every shape but a mesh: closed forms (kept apart from the mesh's reads so that the compiler keeps
    inlining them into the loops)."""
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
def _mesh_violation(points, prm, grid, margin):
    total = 0.0
    for i in range(points.shape[0]):
        total += mesh_depth(prm, grid, margin, points[i, 0], points[i, 1], points[i, 2])
    return total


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
        if kind == MESH:   # the grid where it decides, the exact distance where it cannot
            total += _mesh_violation(points, prm, grid, margin)
            continue
        for i in range(n):
            d = margin - primitive_distance(kind, prm, points[i, 0], points[i, 1], points[i, 2])
            if d > 0.0:
                total += d
    return total


@njit(cache=True)
def _distances_to(points, kind, prm, grid, out):
    """out[i]: the signed distance of point i to one shape (a mesh's reads stay out of the primitives' loop,
    which the compiler then keeps tight)."""
    if kind == MESH:
        for i in range(points.shape[0]):
            out[i] = mesh_distance(prm, grid, points[i, 0], points[i, 1], points[i, 2])
    else:
        for i in range(points.shape[0]):
            out[i] = primitive_distance(kind, prm, points[i, 0], points[i, 1], points[i, 2])


@njit(cache=True)
def min_distances(points, kinds, params, grid):
    """Per shape, the smallest signed distance over the points."""
    res = [math.inf for _ in range(kinds.shape[0])]
    d = np.empty(points.shape[0])
    for k in range(kinds.shape[0]):
        _distances_to(points, kinds[k], params[k], grid, d)
        for i in range(points.shape[0]):
            if d[i] < res[k]:
                res[k] = d[i]
    return res


@njit(cache=True)
def point_clearance(points, kinds, params, grid, margins):
    """Per point: the smallest signed distance minus margin over the shapes (>= 0: clear) [m]."""
    out = np.full(points.shape[0], np.inf)
    d = np.empty(points.shape[0])
    for k in range(kinds.shape[0]):
        _distances_to(points, kinds[k], params[k], grid, d)
        for i in range(points.shape[0]):
            c = d[i] - margins[k]
            if c < out[i]:
                out[i] = c
    return out
