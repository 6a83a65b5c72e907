"""The coworker's speed zones on the arm's links: where a link comes nearer a ruled safety area than the tool, the
speed of its nearest point is capped by the area's rule (safety.zones caps the tool point itself).

Per row of joints, each link whose bounding sphere may lie within a rule's zone gets coal's exact distance and
nearest point; that point, fixed in the link, is followed to the next row, so its displacement over a step is
the material point's (a time stretch scales its speed as the tool's).
"""
from dataclasses import dataclass

import numpy as np

from cobotplan.arm.clearance import _hulls, coal_shape
from cobotplan.arm.reach_bound import reach_from_joints
from cobotplan.geometry.shapes import KeepOuts, Shape


CHUNK_ROWS = 20_000


@dataclass(frozen=True)
class LinkZoneSteps:
    """Per step k (row k to k + 1): the cap [m/s] on the nearest link point's speed (inf: no link is nearer the
    area than the tool within a zone), how far that point moves over the step [m], and the link's name."""

    cap_m_s: np.ndarray
    displacement_m: np.ndarray
    link: np.ndarray


def _nearest(coal, hull, shape, shape_tf, poses: np.ndarray, request, result) -> tuple[np.ndarray, np.ndarray]:
    """coal's distance from the hull at each pose to the shape, and the hull's nearest point (world)."""
    d = np.empty(len(poses))
    point = np.empty((len(poses), 3))
    for r, pose in enumerate(poses):
        result.clear()
        d[r] = coal.distance(hull, coal.Transform3s(pose[:3, :3], pose[:3, 3]), shape, shape_tf, request, result)
        point[r] = result.getNearestPoint1()
    return d, point


def link_zone_steps(arm, joints: np.ndarray, tool_xyz: np.ndarray, shapes: tuple[Shape, ...],
                    mass_kg: float, speed_per_m: np.ndarray | None = None) -> LinkZoneSteps | None:
    """The links' zone caps along rows of joints (None: no ruled area, or fewer than two rows). speed_per_m (per
    step): the fastest a point moving 1 m over the step can go [1/s] (1 / dt for setpoints); a step on which
    no point of a link can reach its cap at that rate (the reach bound on its joints' steps) is skipped: no cap
    binds there."""
    import coal

    from cobotplan.safety.zones import rule_cap, ruled_areas

    areas = ruled_areas(shapes)
    joints = np.ascontiguousarray(joints, float)
    n = len(joints)
    if not areas or n < 2:
        return None
    hulls = _hulls(arm)
    cap = np.full(n - 1, np.inf)
    moved = np.zeros(n - 1)
    names = np.full(n - 1, "", dtype=object)
    request, result = coal.DistanceRequest(), coal.DistanceResult()
    reach = reach_from_joints(arm)                                  # (links, dof) [m/rad]
    step_bound = np.abs(np.diff(joints, axis=0)) @ reach.T           # (steps, links): no link point moves more [m]
    if speed_per_m is not None:
        step_bound = step_bound * np.asarray(speed_per_m, float)[:, None]   # ... nor faster [m/s]
    for first in range(0, n - 1, CHUNK_ROWS):   # the frames of a chunk at a time: a long move's are GBs
        last = min(first + CHUNK_ROWS, n - 1)
        frames = arm.frames(joints[first:last + 1])     # (rows, dof + 1, 4, 4)
        for area in areas:
            keep = KeepOuts((area,))
            tool_d = keep.clearance(tool_xyz[first:last], exact=True) + area.margin
            shape, centre = coal_shape(area)
            area_tf = coal.Transform3s(np.eye(3), centre)
            rule = area.collaboration
            for k, link in enumerate(arm.links):
                origins = np.ascontiguousarray(frames[:-1, link.joint, :3, 3])
                lower = keep.clearance(origins) + area.margin - link.radius     # the hull is no nearer
                near = (lower <= rule.zone_m) & (lower < tool_d)
                if speed_per_m is not None:   # the least cap it may meet there: at its nearest possible
                    least = rule_cap(rule, lower, mass_kg)
                    near &= step_bound[first:last, k] > least
                rows = np.flatnonzero(near)
                if not rows.size:
                    continue
                poses = frames[:, link.joint] @ link.placement                  # (rows + 1, 4, 4)
                d, point = _nearest(coal, hulls[k], shape, area_tf, poses[rows], request, result)
                keep_rows = (d <= rule.zone_m) & (d < tool_d[rows])
                rows, d, point = rows[keep_rows], d[keep_rows], point[keep_rows]
                if not rows.size:
                    continue
                # the nearest point, fixed in the link, at the next row: R' R^T (p - t) + t'
                here, there = poses[rows], poses[rows + 1]
                local = np.einsum("nji,nj->ni", here[:, :3, :3], point - here[:, :3, 3])
                after = np.einsum("nij,nj->ni", there[:, :3, :3], local) + there[:, :3, 3]
                c = rule_cap(rule, d, mass_kg)
                step = np.linalg.norm(after - point, axis=1)
                at = first + rows
                binds = step / c > moved[at] / cap[at]    # the link point that binds most on this step
                at, c, step = at[binds], c[binds], step[binds]
                cap[at], moved[at], names[at] = c, step, link.name
    return LinkZoneSteps(cap, moved, names)
