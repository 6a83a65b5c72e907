"""Compiled signed distances (negative inside) and the constraint violation of Algorithm 1."""
import math

from numba import njit

# Shape kinds (see geometry.shapes.ShapeKind).
SPHERE, BOX, CYLINDER, REACH = 0, 1, 2, 3


@njit(cache=True)
def signed_distance(kind, prm, x, y, z):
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
def violation(points, kinds, params, margins):
    """Sum over points and shapes of how deep each point is inside margin: 0 iff all clear."""
    total = 0.0
    for i in range(points.shape[0]):
        x, y, z = points[i, 0], points[i, 1], points[i, 2]
        for k in range(kinds.shape[0]):
            d = margins[k] - signed_distance(kinds[k], params[k], x, y, z)
            if d > 0.0:
                total += d
    return total


@njit(cache=True)
def min_distances(points, kinds, params):
    """Per shape, the smallest signed distance over the points."""
    res = [math.inf for _ in range(kinds.shape[0])]
    for k in range(kinds.shape[0]):
        for i in range(points.shape[0]):
            d = signed_distance(kinds[k], params[k], points[i, 0], points[i, 1], points[i, 2])
            if d < res[k]:
                res[k] = d
    return res
