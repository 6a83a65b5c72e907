"""The links' sweep proxy a search can afford, judged against the exact check (coal on the hulls)."""
import numpy as np
from scipy.spatial import ConvexHull

from arm.common import PACE_M_S, gen3
from cobotplan.arm.checks import follow
from cobotplan.arm.clearance import link_clearance
from cobotplan.arm.surface import SURFACE_SPACING_M, surface_points
from cobotplan.arm.sweep import ArmSweep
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
