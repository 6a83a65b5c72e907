"""How deep the arm's links sweep into the shapes' margins along a tool path: fast enough for a search.

`checks.follow` judges a trajectory exactly (IK at every setpoint, coal on the links' convex hulls).
A search needs thousands of candidates a second, so this is a proxy: IK at a few points along the
path, and each link's convex hull as points spread over its surface (a shape that reaches into a
hull reaches through its surface) against each shape's signed distance. A contact between the
points or between path samples can be missed, so what the proxy passes is checked exactly before
it is reported; a pad on every margin (SWEEP_PAD_M) makes that rare. (Vertices alone miss the
middle of a long face by centimetres; a capsule round a link was measured 18 mm fatter than its hull.)
"""
from dataclasses import dataclass

import numpy as np

from cobotplan._jit import njit
from cobotplan.arm.clearance import link_shapes
from cobotplan.arm.model import Arm
from cobotplan.geometry._sdf import signed_distance
from cobotplan.geometry.shapes import KeepOuts, Shape

SWEEP_PAD_M = 0.003        # added to every margin: room for what the samples miss
SWEEP_IK_TOLERANCE = 1e-7  # [m, rad] a proxy needs no more (follow solves to 1e-10)
REACH_TOLERANCE = 1e-5     # an IK residual above this counts: the tool point is out of reach
SURFACE_SPACING_M = 0.012  # one point of a link's hull surface per voxel this wide


def surface_points(vertices: np.ndarray, spacing_m: float) -> np.ndarray:
    """Points on the convex hull's surface: its vertices and its faces sampled, one per voxel of spacing_m."""
    from scipy.spatial import ConvexHull

    tris = vertices[ConvexHull(vertices).simplices]          # (faces, 3, 3)
    # each face on a barycentric grid fine enough for its longest edge (faces of one grid size at once)
    per_face = np.ceil(np.linalg.norm(tris - np.roll(tris, 1, axis=1), axis=2).max(axis=1) / (0.5 * spacing_m))
    dense = [vertices]
    for n in np.unique(per_face).astype(int):
        i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
        keep = i + j <= n
        w = np.column_stack([i[keep], j[keep]]) / n
        group = tris[per_face == n]
        dense.append((group[:, :1] + w[None, :, :1] * (group[:, 1:2] - group[:, :1])
                      + w[None, :, 1:] * (group[:, 2:] - group[:, :1])).reshape(-1, 3))
    dense = np.vstack(dense)
    _, first = np.unique(np.floor(dense / spacing_m).astype(np.int64), axis=0, return_index=True)
    return dense[np.sort(first)]


_CLOUDS: dict[tuple[str, str], tuple] = {}


def _clouds(arm: Arm) -> tuple:
    """Per link: its joint, its hull's surface points (in the joint's frame, stacked, with each link's start
    index) and a sphere round them (centre, radius). Built once per arm and process (about a second)."""
    key = (arm.urdf_sha256, arm.tool_frame)
    if key not in _CLOUDS:
        links = arm.links
        clouds = [surface_points(link.vertices @ link.placement[:3, :3].T + link.placement[:3, 3], SURFACE_SPACING_M)
                  for link in links]
        start = np.concatenate([[0], np.cumsum([len(p) for p in clouds])]).astype(np.int64)
        points = np.ascontiguousarray(np.vstack(clouds)) if links else np.zeros((0, 3))
        centre = np.array([0.5 * (p.min(axis=0) + p.max(axis=0)) for p in clouds]).reshape(-1, 3)
        radius = np.array([np.linalg.norm(p - c, axis=1).max() for p, c in zip(clouds, centre)])
        _CLOUDS[key] = (np.array([link.joint for link in links], dtype=np.int64), points, start, centre, radius)
    return _CLOUDS[key]


@dataclass(frozen=True)
class SweepResult:
    penetration_m: float      # summed over samples, links and shapes: the deepest surface point's depth (0: clear)
    worst_m: float            # the deepest one [m]
    reach_m: float            # summed IK residual beyond REACH_TOLERANCE (0: every point reached)

    @property
    def violation(self) -> float:
        return self.penetration_m + self.reach_m


class ArmSweep:
    """The arm and the shapes its links keep clear of, each margin padded by pad_m."""

    def __init__(self, arm: Arm, shapes: tuple[Shape, ...], pad_m: float = SWEEP_PAD_M):
        self.arm = arm
        keep = KeepOuts(link_shapes(shapes))
        self.kinds, self.params, self.margins = keep.kinds, keep.params, keep.margins + pad_m
        self.link_joint, self.points, self.point_start, self.centre, self.bound = _clouds(arm)
        self._q0: dict[bytes, np.ndarray] = {}

    def start_pose(self, point: np.ndarray) -> np.ndarray:
        """The joints at the path's first point (every candidate of a move starts there: solved once)."""
        key = np.asarray(point, float).tobytes()
        if key not in self._q0:
            self._q0[key] = self.arm.solve(point)[0]
        return self._q0[key]

    def joints(self, points: np.ndarray, duration_s: float) -> tuple[np.ndarray, np.ndarray]:
        """IK along points (in order, one continuous branch, timed as duration_s): joints and residuals."""
        dt = duration_s / max(len(points) - 1, 1)
        joints, residuals, _ = self.arm.track(points, self.start_pose(points[0]), dt, tolerance=SWEEP_IK_TOLERANCE)
        return joints, residuals

    def sweep(self, points: np.ndarray, duration_s: float) -> SweepResult:
        """How deep the links go into the padded margins along the tool points."""
        points = np.ascontiguousarray(points, float)
        if not self.kinds.size or len(points) == 0:
            return SweepResult(0.0, 0.0, 0.0)
        joints, residuals = self.joints(points, duration_s)
        return self.depth(joints, residuals)

    def depth(self, joints: np.ndarray, residuals: np.ndarray | None = None) -> SweepResult:
        frames = self.arm.frames(joints)
        total, worst = _links_depth(frames, self.link_joint, self.centre, self.bound, self.points, self.point_start,
                                        self.kinds, self.params, self.margins)
        reach = 0.0 if residuals is None else float(np.sum(np.maximum(residuals - REACH_TOLERANCE, 0.0)))
        return SweepResult(float(total), float(worst), reach)


@njit(cache=True)
def _links_depth(frames, link_joint, centre, bound, points, point_start, kinds, params, margins):
    """Sum and max over frame rows, links and shapes of the deepest surface point's
    (margin - signed distance), where positive."""
    total, worst = 0.0, 0.0
    for i in range(frames.shape[0]):
        for k in range(link_joint.shape[0]):
            F = frames[i, link_joint[k]]
            mx = F[0, 0] * centre[k, 0] + F[0, 1] * centre[k, 1] + F[0, 2] * centre[k, 2] + F[0, 3]
            my = F[1, 0] * centre[k, 0] + F[1, 1] * centre[k, 1] + F[1, 2] * centre[k, 2] + F[1, 3]
            mz = F[2, 0] * centre[k, 0] + F[2, 1] * centre[k, 1] + F[2, 2] * centre[k, 2] + F[2, 3]
            for s in range(kinds.shape[0]):
                if signed_distance(kinds[s], params[s], mx, my, mz) - bound[k] > margins[s]:
                    continue
                deepest = 0.0
                for v in range(point_start[k], point_start[k + 1]):
                    x = F[0, 0] * points[v, 0] + F[0, 1] * points[v, 1] + F[0, 2] * points[v, 2] + F[0, 3]
                    y = F[1, 0] * points[v, 0] + F[1, 1] * points[v, 1] + F[1, 2] * points[v, 2] + F[1, 3]
                    z = F[2, 0] * points[v, 0] + F[2, 1] * points[v, 1] + F[2, 2] * points[v, 2] + F[2, 3]
                    deepest = max(deepest, margins[s] - signed_distance(kinds[s], params[s], x, y, z))
                total += deepest
                worst = max(worst, deepest)
    return total, worst
