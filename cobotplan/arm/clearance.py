"""Clearance of every arm link to the keep-out shapes, exact (coal, convex hulls) where it is close.

The links are checked at every setpoint, without computing every setpoint: between two setpoints a
point of a link moves at most sum over the joints below it of (reach of the link from that joint) x
|joint step|, so a link with clearance c at setpoint a stays clear until that bound reaches c. Where
a lower bound from the link's bounding sphere already shows it clear, coal is not called.
"""
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from cobotplan.arm.least import refine_least
from cobotplan.arm.model import Arm
from cobotplan.arm.reach_bound import motion_bounds
from cobotplan.geometry.shapes import KeepOuts, Role, Shape, ShapeKind

# A bounding-sphere bound this much above the margin is taken as it is, without the exact distance.
EXACT_WITHIN_M = 0.05


@dataclass(frozen=True)
class LinkClearance:
    min_clearance_m: float        # smallest link-to-shape distance seen minus that shape's margin [m]
    link: str                     # where that was
    shape: str
    setpoint: int
    violations: int               # checked setpoints with a link inside a margin
    first_violation: int = -1     # the earliest of them (-1: none)


def link_shapes(shapes: tuple[Shape, ...]) -> tuple[Shape, ...]:
    """The shapes links must keep clear of: obstacles and safety areas (the tool-point reach is not one)."""
    return tuple(s for s in shapes if s.role in (Role.OBSTACLE, Role.SAFETY_AREA))


def coal_shape(shape: Shape):
    """coal's geometry of a shape and where its centre is (a mesh: its triangles' BVH, in the cell's frame)."""
    if shape.solid is not None:
        return _coal_mesh(shape.solid.mesh), np.zeros(3)
    return _coal_shape(shape.kind, shape.params)


@lru_cache(maxsize=16)
def _coal_mesh(mesh):
    import coal

    bvh = coal.BVHModelOBBRSS()
    bvh.beginModel(mesh.triangles, len(mesh.vertices))
    bvh.addVertices(mesh.vertices)
    bvh.addTriangles(mesh.faces)
    bvh.endModel()
    return bvh


def _inside_solid(shape: Shape, point: np.ndarray) -> bool:
    """Is the point inside a closed mesh? coal's distance from a hull to a BVH is that to the triangles, so a
    link wholly inside a solid meets none: one point of the hull inside decides. The grid settles most points;
    its lower bound is never above the distance, nor more than twice its error bound below."""
    solid = shape.solid
    if solid is None or not solid.mesh.closed or solid.growth is not None:
        return False
    read = float(shape.signed_distance(point, exact=False)[0])
    if read > 0.0:
        return False
    if read + 2.0 * solid.grid.bound_m < 0.0:
        return True
    return float(solid.mesh.distance(point)[0]) < 0.0


@lru_cache(maxsize=64)
def _coal_shape(kind: ShapeKind, params: tuple[float, ...]):
    import coal

    if kind == ShapeKind.SPHERE:
        return coal.Sphere(params[3]), np.array(params[:3])
    if kind == ShapeKind.BOX:
        lo, hi = np.array(params[:3]), np.array(params[3:6])
        return coal.Box(*(hi - lo)), 0.5 * (lo + hi)
    if kind == ShapeKind.CYLINDER:
        cx, cy, r, z0, z1 = params[:5]
        return coal.Cylinder(r, z1 - z0), np.array([cx, cy, 0.5 * (z0 + z1)])
    raise ValueError(kind)


_HULLS: dict[tuple[str, str], list] = {}


def _hulls(arm: Arm) -> list:
    """coal's convex hull of every link, built once per arm and process (the links follow from the URDF and
    the tool frame's chain)."""
    key = (arm.urdf_sha256, arm.tool_frame)
    if key not in _HULLS:
        import coal
        import pinocchio  # noqa: F401 - registers the std::vector<Vec3> converter convexHull takes

        _HULLS[key] = [coal.Convex.convexHull(list(link.vertices), False, "") for link in arm.links]
    return _HULLS[key]


def link_clearance(arm: Arm, joints: np.ndarray, shapes: tuple[Shape, ...],
                   least_within_m: float | None = None) -> LinkClearance:
    """The smallest clearance of any link to any shape over every row of joints (rows: setpoints). Contact is
    found at every row; the least clearance is the least coal met on the rows it judged, which the motion bound
    can skip, unless least_within_m is given: then it is the least over every row to within that (arm.least,
    a few times the cost)."""
    import coal

    from cobotplan.arm import _kinematics

    shapes = link_shapes(shapes)
    if not shapes or not arm.links or len(joints) == 0:
        return LinkClearance(np.inf, "", "", -1, 0)
    joints = np.ascontiguousarray(joints, float)
    hulls = _hulls(arm)
    keep = KeepOuts(shapes)
    coal_shapes = [coal_shape(s) for s in shapes]
    identity = np.eye(3)
    shape_tf = [coal.Transform3s(identity, centre) for _, centre in coal_shapes]
    margins = np.array([s.margin for s in shapes])
    motion = motion_bounds(arm, joints)                                       # (n, links) bound on distance moved
    request, result = coal.DistanceRequest(), coal.DistanceResult()
    frames_cache: dict[int, np.ndarray] = {}

    def frames(i):
        f = frames_cache.get(i)
        if f is None:
            f = _kinematics.joint_frames(joints[i], arm.placements, arm.axes, arm.tool)
            if len(frames_cache) > 4096:
                frames_cache.clear()
            frames_cache[i] = f
        return f

    def at(k, a, below):
        """Link k's clearance at row a (coal for each shape whose sphere bound is at most `below`, else the
        bound), the shape it is to, whether it is exact (coal's, every bound above it), and the least of coal's
        distances and its shape (inf: coal was not called)."""
        link = arm.links[k]
        F = frames(a)
        pose = F[link.joint] @ link.placement
        bounds = keep.min_distances(F[link.joint][None, :3, 3], exact=False) - link.radius - margins
        clearance, where, is_exact, coal_least, coal_where = np.inf, "", False, np.inf, ""
        for s, (shape, _), tf, margin, bound in zip(shapes, coal_shapes, shape_tf, margins, bounds):
            if bound > below:
                c, judged = bound, False
            else:
                result.clear()
                c = coal.distance(hulls[k], coal.Transform3s(pose[:3, :3], pose[:3, 3]), shape, tf,
                                  request, result) - margin
                if s.solid is not None and c + margin > 0.0 and _inside_solid(s, pose[:3, :3] @ link.vertices[0]
                                                                             + pose[:3, 3]):
                    c = -margin - float(result.min_distance)   # wholly inside: as deep as it is from the surface
                judged = True
                if c < coal_least:
                    coal_least, coal_where = c, s.name
            if c < clearance:
                clearance, where, is_exact = c, s.name, judged
        return clearance, where, is_exact, coal_least, coal_where

    best = loose = (np.inf, "", "", -1)
    loose_link = -1
    violations = set()
    n = len(joints)
    lower, judged = np.full((len(arm.links), n), -np.inf), np.zeros((len(arm.links), n), dtype=bool)
    for k, link in enumerate(arm.links):
        a = 0
        while a < n:
            clearance, where, is_exact, coal_least, coal_where = at(k, a, EXACT_WITHIN_M)
            lower[k, a], judged[k, a] = clearance, is_exact
            if coal_least < best[0]:   # the least of coal's distances found, as the figure
                best = (coal_least, link.name, coal_where, a)
            if clearance < 0:
                violations.add(a)
                a += 1
                continue
            if clearance < loose[0]:
                loose, loose_link = (clearance, link.name, where, a), k
            # the first setpoint the link may have moved `clearance` by
            limit = motion[a, k] + clearance
            until = max(a + 1, int(np.searchsorted(motion[:, k], limit, side="right")))
            lower[k, a + 1:until] = clearance - (motion[a + 1:until, k] - motion[a, k])
            a = until
    if least_within_m is not None and loose_link >= 0:
        # the least over the setpoints to within least_within_m (arm.least), from coal's distance where the
        # least so far is a bound (nothing came within EXACT_WITHIN_M)
        if best[3] < 0:
            c, where = at(loose_link, loose[3], np.inf)[:2]
            lower[loose_link, loose[3]], judged[loose_link, loose[3]] = c, True
            best = (c, loose[1], where, loose[3])
        for k in np.argsort(lower.min(axis=1), kind="stable"):
            c, a = refine_least(lower[k], judged[k], motion[:, k], lambda row, k=int(k): at(k, row, best[0])[0],
                                best[0], least_within_m)
            if a >= 0:
                best = (c, arm.links[k].name, at(int(k), a, np.inf)[1], a)
    if best[3] < 0:   # nothing came near: the bounds are the figures
        best = loose
    return LinkClearance(float(best[0]), best[1], best[2], int(best[3]), len(violations),
                         min(violations) if violations else -1)
