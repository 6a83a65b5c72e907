"""Each link's convex hull as points spread over its surface, in its joint's frame: what the sweep
(arm.sweep) tests against the shapes' signed distances (a shape that reaches into a hull reaches
through its surface). The points come in small clusters, each inside a sphere, so that the sweep skips
a cluster whose sphere shows that none of its points can be deeper than the deepest found."""
from dataclasses import dataclass

import numpy as np

from cobotplan.arm.model import Arm

SURFACE_SPACING_M = 0.012  # one point of a link's hull surface per voxel this wide
CLUSTER_POINTS = 24        # a cluster is split in two, across its widest extent, until it has no more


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


def clusters(points: np.ndarray, most: int = CLUSTER_POINTS) -> list[np.ndarray]:
    """points split into groups of at most `most`, each halved at its median across its widest extent."""
    if len(points) <= most:
        return [points]
    axis = int(np.argmax(points.max(axis=0) - points.min(axis=0)))
    order = np.argsort(points[:, axis], kind="stable")
    half = len(points) // 2
    return clusters(points[order[:half]], most) + clusters(points[order[half:]], most)


def _sphere(points: np.ndarray) -> tuple[np.ndarray, float]:
    """A sphere round points: their bounding box's centre and the farthest point from it."""
    centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
    return centre, float(np.linalg.norm(points - centre, axis=1).max())


@dataclass(frozen=True)
class LinkClouds:
    """Every link's surface points, stacked: link k's are points[start[k]:start[k + 1]], in the frame of
    joint[k] (-1: the base); a sphere round each link's points (centre in that frame, radius). The points
    are ordered by cluster: link k's clusters are link_cluster[k] up to link_cluster[k + 1], and cluster
    g's points are points[cluster_start[g]:cluster_start[g + 1]], inside a sphere (cluster_centre,
    cluster_radius, in the link's frame)."""

    joint: np.ndarray           # (links,) int64
    points: np.ndarray          # (total, 3)
    start: np.ndarray           # (links + 1,) int64
    centre: np.ndarray          # (links, 3)
    radius: np.ndarray          # (links,)
    link_cluster: np.ndarray    # (links + 1,) int64
    cluster_start: np.ndarray   # (clusters + 1,) int64
    cluster_centre: np.ndarray  # (clusters, 3)
    cluster_radius: np.ndarray  # (clusters,)


_CLOUDS: dict[tuple[str, str], LinkClouds] = {}


def link_clouds(arm: Arm) -> LinkClouds:
    """Built once per arm and process (about a second)."""
    key = (arm.urdf_sha256, arm.tool_frame)
    if key not in _CLOUDS:
        links = arm.links
        grouped = [clusters(surface_points(link.vertices @ link.placement[:3, :3].T + link.placement[:3, 3],
                                           SURFACE_SPACING_M)) for link in links]
        clouds = [np.vstack(groups) for groups in grouped]
        flat = [g for groups in grouped for g in groups]
        start = np.concatenate([[0], np.cumsum([len(p) for p in clouds])]).astype(np.int64)
        points = np.ascontiguousarray(np.vstack(clouds)) if links else np.zeros((0, 3))
        spheres = [_sphere(p) for p in clouds]
        cluster_spheres = [_sphere(g) for g in flat]
        _CLOUDS[key] = LinkClouds(
            np.array([link.joint for link in links], dtype=np.int64), points, start,
            np.array([c for c, _ in spheres]).reshape(-1, 3), np.array([r for _, r in spheres]),
            np.concatenate([[0], np.cumsum([len(groups) for groups in grouped])]).astype(np.int64),
            np.concatenate([[0], np.cumsum([len(g) for g in flat])]).astype(np.int64),
            np.array([c for c, _ in cluster_spheres]).reshape(-1, 3), np.array([r for _, r in cluster_spheres]))
    return _CLOUDS[key]
