"""The links' sweep proxy a search can afford, judged against the exact check (coal on the hulls)."""
import os

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from arm.common import PACE_M_S, gen3
from cobotplan.arm.follow import follow
from cobotplan.arm.clearance import link_clearance
from cobotplan.arm.surface import CLUSTER_POINTS, SURFACE_SPACING_M, link_clouds, surface_points
from cobotplan.arm.sweep import ArmSweep
from cobotplan.geometry._sdf import signed_distance
from cobotplan.geometry.shapes import Role, Shape, ShapeKind

LINE = np.linspace([0.5, -0.2, 0.25], [0.5, 0.2, 0.25], 1500)


def _elbow_pillar(arm, joints, k: int, radius: float, role=Role.OBSTACLE) -> Shape:
    """A post beside the elbow (joint_4's frame, high above the tool) at setpoint k."""
    elbow = arm.frames(joints[k:k + 1])[0, 3, :3, 3]
    return Shape("pillar", ShapeKind.CYLINDER, (elbow[0] + 0.06, elbow[1], radius, 0.0, elbow[2] + 0.2), 0.02, role)


def test_surface_points_lie_on_the_hull_and_cover_its_vertices():
    link = gen3().links[2]
    points = surface_points(link.vertices, SURFACE_SPACING_M)
    hull = ConvexHull(link.vertices)
    plane = points @ hull.equations[:, :3].T + hull.equations[:, 3]   # <= 0 inside, 0 on a face
    assert plane.max() < 1e-9 and np.all(np.abs(plane).min(axis=1) < 1e-9)
    gap = np.linalg.norm(link.vertices[:, None] - points[None], axis=2).min(axis=1)
    assert gap.max() < SURFACE_SPACING_M * np.sqrt(3)
    from_vertices = np.linalg.norm(points[:, None] - link.vertices[None], axis=2).min(axis=1)
    assert from_vertices.max() > 2 * SURFACE_SPACING_M   # the faces are sampled, not only the corners


def test_the_sweep_depth_is_the_exact_link_depth_within_the_sampling():
    """A ball dipping into the links round the elbow (not through them: surface points see no deeper
    than the ball and its margin are wide). Vertices alone, or a capsule round each link, are
    centimetres off here (see arm.sweep)."""
    arm = gen3()
    joints = follow(arm, np.arange(len(LINE)) * 1e-3, LINE, (), PACE_M_S).joints
    elbow = arm.frames(joints[750:751])[0, 3, :3, 3]
    compared = 0
    for direction in ((0.0, 0.0, 1.0), (-1.0, 0.0, 0.0)):
        for offset in np.linspace(0.06, 0.12, 7):
            ball = Shape("ball", ShapeKind.SPHERE, (*(elbow + offset * np.array(direction)), 0.04), 0.02,
                         Role.OBSTACLE)
            exact = -link_clearance(arm, joints, (ball,)).min_clearance_m
            if not 0.0 < exact < 0.05:
                continue
            proxy = ArmSweep(arm, (ball,), PACE_M_S, pad_m=0.0).depth(joints).worst_m
            assert abs(proxy - exact) < 0.5 * SURFACE_SPACING_M, (direction, offset, proxy, exact)
            compared += 1
    assert compared >= 6


def test_a_clear_path_sweeps_nothing_and_a_blocked_one_more_the_more_it_is_padded():
    arm = gen3()
    joints = follow(arm, np.arange(len(LINE)) * 1e-3, LINE, (), PACE_M_S).joints
    far = Shape("far", ShapeKind.SPHERE, (-0.5, -0.5, 0.2, 0.05), 0.02, Role.OBSTACLE)
    assert ArmSweep(arm, (far,), PACE_M_S).sweep(LINE[::60]).violation == 0.0
    area = _elbow_pillar(arm, joints, 750, 0.04, Role.SAFETY_AREA)
    depths = [ArmSweep(arm, (area,), PACE_M_S, pad_m=pad).sweep(LINE[::60]).violation for pad in (0.0, 0.01, 0.02)]
    assert 0.0 < depths[0] < depths[1] < depths[2]
    assert ArmSweep(arm, (area,), PACE_M_S).sweep(LINE[::60]).reach_m == 0.0


def test_a_point_out_of_reach_counts():
    arm = gen3()
    points = np.linspace([0.5, 0.0, 0.3], [1.6, 0.0, 0.3], 12)   # the Gen3 reaches about 0.9 m
    far = Shape("far", ShapeKind.SPHERE, (-0.5, -0.5, 0.2, 0.05), 0.02, Role.OBSTACLE)
    assert ArmSweep(arm, (far,), PACE_M_S).sweep(points).reach_m > 0.1


def test_each_links_clusters_hold_its_points_inside_their_spheres():
    c = link_clouds(gen3())
    for k in range(len(c.joint)):
        first, last = c.link_cluster[k], c.link_cluster[k + 1]
        assert c.cluster_start[first] == c.start[k] and c.cluster_start[last] == c.start[k + 1]
        for g in range(first, last):
            points = c.points[c.cluster_start[g]:c.cluster_start[g + 1]]
            assert 0 < len(points) <= CLUSTER_POINTS
            assert np.linalg.norm(points - c.cluster_centre[g], axis=1).max() <= c.cluster_radius[g] + 1e-15


@pytest.mark.parametrize("seed", range(int(os.environ.get("COBOTPLAN_SWEEP_CASES", "6"))))
def test_the_sweep_skipping_clusters_finds_what_every_point_finds(seed):
    """Seeded random balls round the arm: the depth with clusters skipped is the depth over every surface
    point, sum and max, to the last bit (COBOTPLAN_SWEEP_CASES sets how many cases)."""
    arm = gen3()
    rng = np.random.default_rng(seed)
    joints = follow(arm, np.arange(len(LINE)) * 1e-3, LINE, (), PACE_M_S).joints[::150]
    frames, c = arm.frames(joints), link_clouds(arm)
    near = [frames[rng.integers(len(frames)), c.joint[k]] @ np.r_[c.centre[k], 1.0]
            for k in rng.integers(len(c.joint), size=4)]   # balls round links, some touching
    shapes = tuple(Shape(f"ball{j}", ShapeKind.SPHERE, (*(p[:3] + rng.uniform(-0.15, 0.15, 3)), rng.uniform(0.02, 0.1)),
                         0.02, Role.OBSTACLE) for j, p in enumerate(near))
    sweep = ArmSweep(arm, shapes, PACE_M_S, pad_m=0.0)
    total = worst = 0.0
    for i in range(len(frames)):
        for k in range(len(c.joint)):
            F = frames[i, c.joint[k]]
            points = c.points[c.start[k]:c.start[k + 1]]
            for s in range(len(shapes)):
                world = [F[:3, :3] @ p + F[:3, 3] for p in points]
                deepest = max([0.0] + [sweep.margins[s] - signed_distance(sweep.kinds[s], sweep.params[s], sweep.grid, *w)
                                       for w in world])
                total, worst = total + deepest, max(worst, deepest)
    result = sweep.depth(joints)
    assert total > 0.0   # a case where something is found
    assert result.penetration_m == pytest.approx(total, abs=1e-12) and result.worst_m == pytest.approx(worst, abs=1e-12)
