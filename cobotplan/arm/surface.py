"""Each link's convex hull as points spread over its surface, in its joint's frame: what the sweep
(arm.sweep) tests against the shapes' signed distances (a shape that reaches into a hull reaches
through its surface)."""
from dataclasses import dataclass

import numpy as np

from cobotplan.arm.model import Arm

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


@dataclass(frozen=True)
class LinkClouds:
    """Every link's surface points, stacked: link k's are points[start[k]:start[k + 1]], in the frame of
    joint[k] (-1: the base); a sphere round each link's points (centre in that frame, radius)."""

    joint: np.ndarray     # (links,) int64
    points: np.ndarray    # (total, 3)
    start: np.ndarray     # (links + 1,) int64
    centre: np.ndarray    # (links, 3)
    radius: np.ndarray    # (links,)


_CLOUDS: dict[tuple[str, str], LinkClouds] = {}


def link_clouds(arm: Arm) -> LinkClouds:
    """Built once per arm and process (about a second)."""
    key = (arm.urdf_sha256, arm.tool_frame)
    if key not in _CLOUDS:
        links = arm.links
        clouds = [surface_points(link.vertices @ link.placement[:3, :3].T + link.placement[:3, 3], SURFACE_SPACING_M)
                  for link in links]
        start = np.concatenate([[0], np.cumsum([len(p) for p in clouds])]).astype(np.int64)
        points = np.ascontiguousarray(np.vstack(clouds)) if links else np.zeros((0, 3))
        centre = np.array([0.5 * (p.min(axis=0) + p.max(axis=0)) for p in clouds]).reshape(-1, 3)
        radius = np.array([np.linalg.norm(p - c, axis=1).max() for p, c in zip(clouds, centre)])
        _CLOUDS[key] = LinkClouds(np.array([link.joint for link in links], dtype=np.int64), points, start,
                                  centre, radius)
    return _CLOUDS[key]
