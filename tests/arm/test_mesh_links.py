"""The links keep clear of a mesh's triangles (coal's BVH), where the tool point is clear: a link crossing the
mesh's surface, and a link wholly inside a solid mesh, which meets no triangle."""
import numpy as np
import pytest
import trimesh

from arm.common import PACE_M_S, gen3, rest_to_rest
from support import mesh_shape

from cobotplan.arm.checks import check_joints
from cobotplan.arm.clearance import link_clearance
from cobotplan.arm.follow import follow
from cobotplan.geometry.kinds import Role


@pytest.fixture(autouse=True)
def own_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))


def _motion():
    arm = gen3()
    line = rest_to_rest([0.5, -0.2, 0.25], [0.5, 0.2, 0.25], 2000)
    motion = follow(arm, np.arange(len(line)) * 1e-3, line, (), PACE_M_S)
    assert motion.report.ok
    return arm, line, motion


def _box_at(centre, size):
    return trimesh.creation.box((size, size, size), transform=trimesh.transformations.translation_matrix(centre))


def test_a_link_through_a_mesh_is_caught_while_the_tool_stays_clear(tmp_path):
    arm, line, motion = _motion()
    elbow = arm.frames(motion.joints)[1000, 3, :3, 3]
    part = mesh_shape(tmp_path, _box_at(elbow, 0.06), name="fixture", margin=0.01, grid_m=0.01)
    assert np.min(part.signed_distance(line)) > 0.05            # the tool point never comes near it
    hit = link_clearance(arm, motion.joints, (part,))
    assert hit.violations > 0 and hit.min_clearance_m < 0 and hit.shape == "fixture"
    report = check_joints(arm, np.arange(len(line)) * 1e-3, motion.joints, line, (part,))
    assert not report.ok and "fixture" in report.first_failure
    far = mesh_shape(tmp_path, _box_at(elbow + [0.0, 0.0, 0.6], 0.06), name="far", margin=0.01, grid_m=0.01)
    assert link_clearance(arm, motion.joints, (far,)).violations == 0


def test_a_link_wholly_inside_a_solid_mesh_is_caught(tmp_path):
    """coal's distance from a hull to a BVH is that to the triangles: a link inside a solid meets none."""
    import coal

    from cobotplan.arm.clearance import _coal_mesh, _hulls

    arm, _, motion = _motion()
    row = motion.joints[1000:1001]
    k = max(range(len(arm.links)), key=lambda i: arm.links[i].radius)   # the largest link
    link = arm.links[k]
    pose = arm.frames(row)[0, link.joint] @ link.placement
    hull = link.vertices @ pose[:3, :3].T + pose[:3, 3]
    lo, hi = hull.min(axis=0), hull.max(axis=0)
    part = mesh_shape(tmp_path, _box_at((lo + hi) / 2, float(np.max(hi - lo)) + 0.04), name="housing",
                      grid_m=0.01)
    assert np.all(part.signed_distance(hull) < -0.01)            # wholly inside
    result = coal.DistanceResult()
    apart = coal.distance(_hulls(arm)[k], coal.Transform3s(pose[:3, :3], pose[:3, 3]), _coal_mesh(part.solid.mesh),
                          coal.Transform3s(), coal.DistanceRequest(), result)
    assert apart > 0.01                                           # coal alone sees it clear of every triangle
    hit = link_clearance(arm, row, (part,))
    assert hit.violations == 1 and hit.min_clearance_m < -0.01


def test_the_mesh_is_a_link_shape_and_its_envelope_copy_is_not(tmp_path):
    from cobotplan.arm.clearance import link_shapes
    from cobotplan.arm.reach import tool_envelope
    from cobotplan.model.cell import _enveloped

    part = mesh_shape(tmp_path, _box_at([0.4, 0.0, 0.1], 0.1), role=Role.OBSTACLE, grid_m=0.01)
    grown = _enveloped(part, tool_envelope(gen3()))
    assert link_shapes((part, grown)) == (part,)
