"""How deep the arm's links sweep into the shapes' margins along a tool path: fast enough for a search.

`checks.follow` judges a trajectory exactly (IK at every setpoint, coal on the links' convex hulls).
A search needs thousands of candidates a second, so this is a proxy: IK at a few points along the
path, and each link's convex hull as points spread over its surface (a shape that reaches into a
hull reaches through its surface) against each shape's signed distance. A contact between the
points or between path samples can be missed, so what the proxy passes is checked exactly before
it is reported; a pad on every margin (SWEEP_PAD_M) makes that rare. (Vertices alone miss the
middle of a long face by centimetres; a capsule round a link was measured 18 mm fatter than its hull.)
The arm's own judged link pairs count the same way (arm.self_sweep), their margin padded alike.
"""
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from cobotplan._jit import njit
from cobotplan.arm.clearance import link_shapes
from cobotplan.arm.model import Arm
from cobotplan.arm.self_sweep import self_depth, self_proxy
from cobotplan.arm.surface import link_clouds
from cobotplan.geometry._mesh_sdf import mesh_distance
from cobotplan.geometry._sdf import MESH, primitive_distance
from cobotplan.geometry.shapes import KeepOuts, Shape

if TYPE_CHECKING:
    from cobotplan.arm.poses import StartPose

SWEEP_PAD_M = 0.003        # added to every margin: room for what the samples miss
SWEEP_IK_TOLERANCE = 1e-7  # [m, rad] a proxy needs no more (follow solves to 1e-10)
REACH_TOLERANCE = 1e-5     # an IK residual above this counts: the tool point is out of reach


@dataclass(frozen=True)
class SweepResult:
    penetration_m: float      # summed over samples, links and shapes: the deepest surface point's depth (0: clear)
    worst_m: float            # the deepest one [m]
    reach_m: float            # summed IK residual beyond REACH_TOLERANCE (0: every point reached)
    self_m: float = 0.0       # summed over samples and judged pairs: how deep the arm's own links meet (0: clear)

    @property
    def violation(self) -> float:
        return self.penetration_m + self.reach_m + self.self_m


class ArmSweep:
    """The arm and the shapes its links keep clear of, each margin padded by pad_m; the IK pulls as it does
    per metre at pace_m_s, the move's speed limit, as `follow` pulls along the move's trajectories (Arm.track)."""

    def __init__(self, arm: Arm, shapes: tuple[Shape, ...], pace_m_s: float, pad_m: float = SWEEP_PAD_M):
        self.arm, self.shapes, self.pace_m_s = arm, shapes, pace_m_s
        keep = KeepOuts(link_shapes(shapes))
        self.kinds, self.params, self.grid = keep.kinds, keep.params, keep.grid
        self.margins = keep.margins + pad_m
        self.clouds = link_clouds(arm)
        self.pad_m, self.own = pad_m, self_proxy(arm)

    def start_pose(self, point: np.ndarray) -> "StartPose":
        """The pose at the path's first point, as follow starts it (every candidate of a move starts there)."""
        from cobotplan.arm.poses import start_pose

        return start_pose(self.arm, point, self.shapes)

    def track(self, points: np.ndarray, q_start: np.ndarray, rest: np.ndarray | None,
              tolerance: float = SWEEP_IK_TOLERANCE) -> tuple[np.ndarray, np.ndarray]:
        """IK along points (in order, one continuous branch) from q_start, pulled toward rest: joints and
        residuals. The pull acts per metre, so a few points along a path pull as its setpoints would."""
        joints, residuals, _ = self.arm.track(points, q_start, self.pace_m_s, tolerance=tolerance, rest=rest)
        return joints, residuals

    def joints(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """IK along points from the start point's pose: joints and residuals."""
        pose = self.start_pose(points[0])
        return self.track(points, pose.joints, pose.rest)

    def sweep(self, points: np.ndarray) -> SweepResult:
        """How deep the links go into the padded margins along the tool points."""
        points = np.ascontiguousarray(points, float)
        if (not self.kinds.size and self.own is None) or len(points) == 0:
            return SweepResult(0.0, 0.0, 0.0)
        joints, residuals = self.joints(points)
        return self.depth(joints, residuals)

    def depth(self, joints: np.ndarray, residuals: np.ndarray | None = None) -> SweepResult:
        frames = self.arm.frames(joints)
        c = self.clouds
        total, worst = _links_depth(frames, c.joint, c.centre, c.radius, c.points, c.link_cluster, c.cluster_start,
                                    c.cluster_centre, c.cluster_radius, self.kinds, self.params, self.grid,
                                    self.margins)
        reach = 0.0 if residuals is None else float(np.sum(np.maximum(residuals - REACH_TOLERANCE, 0.0)))
        own = 0.0
        if self.own is not None:
            own, own_worst = self_depth(self.own, frames, self.arm.base_pose, self.pad_m)
            worst = max(worst, own_worst)
        return SweepResult(float(total), float(worst), reach, float(own))


# a cluster is skipped only where its sphere's bound is this far under the deepest found: float rounding
# cannot then hide a deeper point (the distances are 1-Lipschitz)
CLUSTER_SKIP_SLACK_M = 1e-12


@njit(cache=True)
def _apply(F, p):
    """The point p of a frame F (4 x 4) in the world: F's rotation times p, plus its translation."""
    return (F[0, 0] * p[0] + F[0, 1] * p[1] + F[0, 2] * p[2] + F[0, 3],
            F[1, 0] * p[0] + F[1, 1] * p[1] + F[1, 2] * p[2] + F[1, 3],
            F[2, 0] * p[0] + F[2, 1] * p[1] + F[2, 2] * p[2] + F[2, 3])


@njit(cache=True)
def _links_depth(frames, link_joint, centre, bound, points, link_cluster, cluster_start, cluster_centre,
                 cluster_radius, kinds, params, grid, margins):
    """Sum and max over frame rows, links and shapes of the deepest surface point's
    (margin - signed distance), where positive. A cluster whose sphere shows that none of its points
    goes deeper than the deepest found so far is not looked into."""
    total, worst = 0.0, 0.0
    for i in range(frames.shape[0]):
        for k in range(link_joint.shape[0]):
            F = frames[i, link_joint[k]]
            mx, my, mz = _apply(F, centre[k])
            for s in range(kinds.shape[0]):
                if kinds[s] == MESH:   # apart: a mesh's reads inlined here would slow the primitives' loop
                    deepest = _mesh_depth(F, mx, my, mz, bound[k], link_cluster[k], link_cluster[k + 1], points,
                                          cluster_start, cluster_centre, cluster_radius, params[s], grid, margins[s])
                    total += deepest
                    worst = max(worst, deepest)
                    continue
                if primitive_distance(kinds[s], params[s], mx, my, mz) - bound[k] > margins[s]:
                    continue
                deepest = 0.0
                for g in range(link_cluster[k], link_cluster[k + 1]):
                    cx, cy, cz = _apply(F, cluster_centre[g])
                    reach = margins[s] - primitive_distance(kinds[s], params[s], cx, cy, cz) + cluster_radius[g]
                    if reach + CLUSTER_SKIP_SLACK_M <= deepest:
                        continue
                    for v in range(cluster_start[g], cluster_start[g + 1]):
                        x, y, z = _apply(F, points[v])
                        deepest = max(deepest, margins[s] - primitive_distance(kinds[s], params[s], x, y, z))
                total += deepest
                worst = max(worst, deepest)
    return total, worst


@njit(cache=True)
def _mesh_depth(F, mx, my, mz, bound, first, last, points, cluster_start, cluster_centre, cluster_radius, prm,
                grid, margin):
    """One link's deepest surface point in a mesh's margin (0: none), by the link's clusters, as above."""
    if mesh_distance(prm, grid, mx, my, mz) - bound > margin:
        return 0.0
    deepest = 0.0
    for g in range(first, last):
        cx, cy, cz = _apply(F, cluster_centre[g])
        if margin - mesh_distance(prm, grid, cx, cy, cz) + cluster_radius[g] + CLUSTER_SKIP_SLACK_M <= deepest:
            continue
        for v in range(cluster_start[g], cluster_start[g + 1]):
            x, y, z = _apply(F, points[v])
            deepest = max(deepest, margin - mesh_distance(prm, grid, x, y, z))
    return deepest
