"""Compiled distance to a mesh shape (geometry.mesh_grid): its grid's lower bound, refined to the exact distance
to the triangles (a BVH) where the bound is near enough to decide.

The row a mesh shape gives the kernels (DistanceGrid.header): 0 the grid's offset in the flat array, 1-3 nodes
per axis, 4-6 the first node, 7 the spacing, 8 the grid's bound b, 9 the growth's ball radius, 10-15 the mesh's
bounding box, 16-18 the growth's segment (from, to, count), 19 refine where the grid's read is at most this,
20 the BVH's offset, 21 its node count, 22 the triangles' offset, 23 closed (1) or a thin surface (0), 24-25
the growth's second cover, one ball (its height over the point, its radius; 0: none).
"""
import math

import numpy as np

from cobotplan._jit import njit

NODE = 9          # floats per BVH node (geometry.mesh.bvh): lo xyz, hi xyz, the next node, first triangle, count
TRIANGLE = 9      # floats per triangle: a, b, c
STACK = 64        # the walk's depth: a median-split tree of 2 million triangles is 20 deep
# two ray directions for the winding number, unit, in no plane of a CAD part's faces or edges
RAY_A = (0.5377092042818061, 0.32193245637786067, 0.7792485515938696)
RAY_B = (-0.4120817529658811, 0.7211430676902919, -0.5569033172776058)


@njit(cache=True)
def mesh_distance(prm, grid, x, y, z):
    """The mesh's signed distance grown by balls of radius prm[9] on the segment z + prm[16] .. z + prm[17]
    (prm[18] points), never above the exact one: exact where refined, else the grid's lower bound."""
    count = int(prm[18])
    if count <= 1:
        return _point(prm, grid, x, y, z + prm[16]) - prm[9]
    step = (prm[17] - prm[16]) / (count - 1)
    least = math.inf
    for i in range(count):
        least = min(least, _point(prm, grid, x, y, z + prm[16] + i * step))
    if prm[25] > 0.0:   # the second cover, one ball: the envelope is as clear as the clearer cover
        return max(least - prm[9], _point(prm, grid, x, y, z + prm[24]) - prm[25])
    return least - prm[9]


@njit(cache=True)
def mesh_depth(prm, grid, margin, x, y, z):
    """How deep the point is inside the grown mesh's margin (0: clear), for the search's violation: the grid
    alone where it decides (clear, or in by more than its error), else the exact distance."""
    need = margin + prm[9]
    half = 0.5 * (prm[17] - prm[16])
    mid = z + prm[16] + half
    # 1-Lipschitz: no sample of the segment is nearer than the middle's distance minus half its length, and
    # none is nearer than the segment's distance to the mesh's bounding box
    gx = max(0.0, max(prm[10] - x, x - prm[13]))
    gy = max(0.0, max(prm[11] - y, y - prm[14]))
    gz = max(0.0, max(prm[12] - mid, mid - prm[15]) - half)
    if gx * gx + gy * gy + gz * gz >= need * need:
        return 0.0
    capped = prm[25] > 0.0   # the second cover, one read: clear there is clear
    cap_need, cap_z, cap = margin + prm[25], z + prm[24], 0.0
    if capped:
        cap = grid_read(prm, grid, x, y, cap_z)
        if cap >= cap_need:
            return 0.0
    count = int(prm[18])
    if count > 1 and grid_read(prm, grid, x, y, mid) - half >= need:
        return 0.0
    step = (prm[17] - prm[16]) / (count - 1) if count > 1 else 0.0
    least, deepest = math.inf, 0.0
    for i in range(count):
        zi = z + prm[16] + i * step
        g = grid_read(prm, grid, x, y, zi)
        if g >= need:
            continue
        if g + 2.0 * prm[8] >= need:   # the grid cannot tell: the exact distance
            g = refined(prm, grid, x, y, zi, g)
        least = min(least, g)
    if least < need:
        deepest = need - least
    if deepest > 0.0 and capped:   # the shallower of the two covers' depths
        if cap + 2.0 * prm[8] >= cap_need:
            cap = refined(prm, grid, x, y, cap_z, cap)
        deepest = min(deepest, max(0.0, cap_need - cap))
    return deepest


@njit(cache=True)
def _point(prm, grid, x, y, z):
    g = grid_read(prm, grid, x, y, z)
    if g > prm[19]:
        return g
    return refined(prm, grid, x, y, z, g)


@njit(cache=True)
def refined(prm, grid, x, y, z, g):
    """The exact distance where the grid's read g can tell the side, else the larger of two lower bounds."""
    u = math.sqrt(_nearest_sq(prm, grid, x, y, z))
    if prm[23] < 0.5 or g > 0.0:   # a thin surface has no inside; a positive lower bound proves outside
        return u
    if g + 2.0 * prm[8] < 0.0:     # the read is at most 2 b below the truth: inside
        return -u
    # within 2 b of the surface: the side from the winding number, counted along two rays (signed crossings);
    # where the two disagree (a ray through an edge), the larger of two lower bounds
    a = _crossings(prm, grid, x, y, z, RAY_A[0], RAY_A[1], RAY_A[2])
    b = _crossings(prm, grid, x, y, z, RAY_B[0], RAY_B[1], RAY_B[2])
    if (a == 0) == (b == 0):
        return u if a == 0 else -u
    return max(g, -u)


@njit(cache=True)
def _crossings(prm, grid, x, y, z, dx, dy, dz):
    """The winding number of the closed mesh about p: its triangles' signed crossings of the ray p + t d, t > 0
    (+1 leaving through a face, -1 entering), walked through the BVH's boxes that the ray meets."""
    nodes, tris = int(prm[20]), int(prm[22])
    ix, iy, iz = 1.0 / dx, 1.0 / dy, 1.0 / dz
    stack = np.empty(STACK, np.int64)
    stack[0] = 0
    top = 1
    winding = 0
    while top > 0:
        top -= 1
        n = stack[top]
        o = nodes + NODE * n
        t0x, t1x = (grid[o] - x) * ix, (grid[o + 3] - x) * ix
        t0y, t1y = (grid[o + 1] - y) * iy, (grid[o + 4] - y) * iy
        t0z, t1z = (grid[o + 2] - z) * iz, (grid[o + 5] - z) * iz
        near = max(max(min(t0x, t1x), min(t0y, t1y)), min(t0z, t1z))
        far = min(min(max(t0x, t1x), max(t0y, t1y)), max(t0z, t1z))
        if far < max(near, 0.0):
            continue
        leaf = int(grid[o + 8])
        if leaf > 0:
            first = int(grid[o + 7])
            for t in range(first, first + leaf):
                winding += _crossing(grid, tris + TRIANGLE * t, x, y, z, dx, dy, dz)
            continue
        stack[top] = n + 1
        stack[top + 1] = int(grid[o + 6 + NODE])   # the second child: the node after the first's subtree
        top += 2
    return winding


@njit(cache=True)
def _crossing(grid, o, px, py, pz, dx, dy, dz):
    """+1 if the ray leaves through the triangle (along its normal, (b - a) x (c - a)), -1 if it enters, 0 if
    it misses (Moller and Trumbore's test)."""
    e1x, e1y, e1z = grid[o + 3] - grid[o], grid[o + 4] - grid[o + 1], grid[o + 5] - grid[o + 2]
    e2x, e2y, e2z = grid[o + 6] - grid[o], grid[o + 7] - grid[o + 1], grid[o + 8] - grid[o + 2]
    qx, qy, qz = dy * e2z - dz * e2y, dz * e2x - dx * e2z, dx * e2y - dy * e2x
    det = e1x * qx + e1y * qy + e1z * qz
    if det == 0.0:
        return 0
    sx, sy, sz = px - grid[o], py - grid[o + 1], pz - grid[o + 2]
    u = (sx * qx + sy * qy + sz * qz) / det
    if u < 0.0 or u > 1.0:
        return 0
    rx, ry, rz = sy * e1z - sz * e1y, sz * e1x - sx * e1z, sx * e1y - sy * e1x
    v = (dx * rx + dy * ry + dz * rz) / det
    if v < 0.0 or u + v > 1.0:
        return 0
    if (e2x * rx + e2y * ry + e2z * rz) / det <= 0.0:
        return 0
    return -1 if det > 0.0 else 1   # det = -d . n: positive where the ray runs against the normal (entering)


@njit(cache=True)
def grid_read(prm, grid, x, y, z):
    """The trilinear read minus the bound b, or outside the grid the distance to the mesh's bounding box."""
    nx, ny, nz = int(prm[1]), int(prm[2]), int(prm[3])
    h = prm[7]
    fx, fy, fz = (x - prm[4]) / h, (y - prm[5]) / h, (z - prm[6]) / h
    if fx < 0.0 or fy < 0.0 or fz < 0.0 or fx > nx - 1 or fy > ny - 1 or fz > nz - 1:
        return math.sqrt(_box_sq(prm, 10, x, y, z))   # the bounding box is prm[10:16]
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
def _box_sq(grid, n, x, y, z):
    """Squared distance from p to the box lo xyz, hi xyz at grid[n:n + 6] (0 inside)."""
    dx = max(0.0, max(grid[n] - x, x - grid[n + 3]))
    dy = max(0.0, max(grid[n + 1] - y, y - grid[n + 4]))
    dz = max(0.0, max(grid[n + 2] - z, z - grid[n + 5]))
    return dx * dx + dy * dy + dz * dz


@njit(cache=True)
def _nearest_sq(prm, grid, x, y, z):
    """The squared distance to the nearest triangle: a depth-first walk of the BVH, nearer child first, that
    skips every box no nearer than the best found (a node's first child follows it; its second is the node
    after the first's subtree)."""
    nodes, tris = int(prm[20]), int(prm[22])
    stack = np.empty(STACK, np.int64)
    stack[0] = 0
    top = 1
    best = math.inf
    while top > 0:
        top -= 1
        o = nodes + NODE * stack[top]
        if _box_sq(grid, o, x, y, z) >= best:
            continue
        leaf = int(grid[o + 8])
        if leaf > 0:
            first = int(grid[o + 7])
            for t in range(first, first + leaf):
                best = min(best, triangle_sq(grid, tris + TRIANGLE * t, x, y, z))
            continue
        a = (o - nodes) // NODE + 1
        b = int(grid[nodes + NODE * a + 6])
        da = _box_sq(grid, nodes + NODE * a, x, y, z)
        db = _box_sq(grid, nodes + NODE * b, x, y, z)
        if da < db:   # the nearer is pushed last, so walked first
            a, b, da, db = b, a, db, da
        if da < best:
            stack[top] = a
            top += 1
        if db < best:
            stack[top] = b
            top += 1
    return best


@njit(cache=True)
def triangle_sq(grid, o, px, py, pz):
    """Squared distance from p to the triangle (a, b, c) at grid[o:o + 9]: the closest point found by the
    Voronoi region of p (a vertex, an edge or the face), in barycentric terms."""
    ax, ay, az = grid[o], grid[o + 1], grid[o + 2]
    abx, aby, abz = grid[o + 3] - ax, grid[o + 4] - ay, grid[o + 5] - az
    acx, acy, acz = grid[o + 6] - ax, grid[o + 7] - ay, grid[o + 8] - az
    apx, apy, apz = px - ax, py - ay, pz - az
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    if d1 <= 0.0 and d2 <= 0.0:
        return apx * apx + apy * apy + apz * apz                       # vertex a
    bpx, bpy, bpz = px - grid[o + 3], py - grid[o + 4], pz - grid[o + 5]
    d3 = abx * bpx + aby * bpy + abz * bpz
    d4 = acx * bpx + acy * bpy + acz * bpz
    if d3 >= 0.0 and d4 <= d3:
        return bpx * bpx + bpy * bpy + bpz * bpz                       # vertex b
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:                          # edge ab
        v = d1 / (d1 - d3)
        return _sq(apx - v * abx, apy - v * aby, apz - v * abz)
    cpx, cpy, cpz = px - grid[o + 6], py - grid[o + 7], pz - grid[o + 8]
    d5 = abx * cpx + aby * cpy + abz * cpz
    d6 = acx * cpx + acy * cpy + acz * cpz
    if d6 >= 0.0 and d5 <= d6:
        return cpx * cpx + cpy * cpy + cpz * cpz                       # vertex c
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:                          # edge ac
        w = d2 / (d2 - d6)
        return _sq(apx - w * acx, apy - w * acy, apz - w * acz)
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:            # edge bc
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        bcx, bcy, bcz = grid[o + 6] - grid[o + 3], grid[o + 7] - grid[o + 4], grid[o + 8] - grid[o + 5]
        return _sq(bpx - w * bcx, bpy - w * bcy, bpz - w * bcz)
    denom = va + vb + vc
    if denom <= 0.0:   # a degenerate triangle: its edges decide (the loader drops them; float rounding may not)
        return min(_seg_sq(apx, apy, apz, abx, aby, abz), _seg_sq(apx, apy, apz, acx, acy, acz))
    v, w = vb / denom, vc / denom
    return _sq(apx - v * abx - w * acx, apy - v * aby - w * acy, apz - v * abz - w * acz)   # the face


@njit(cache=True)
def _sq(x, y, z):
    return x * x + y * y + z * z


@njit(cache=True)
def _seg_sq(px, py, pz, dx, dy, dz):
    """Squared distance from p (relative to the segment's start) to the segment of direction d."""
    dd = dx * dx + dy * dy + dz * dz
    t = 0.0 if dd <= 0.0 else min(1.0, max(0.0, (px * dx + py * dy + pz * dz) / dd))
    return _sq(px - t * dx, py - t * dy, pz - t * dz)
