"""A URDF whose collision geometry is boxes, cylinders and spheres is checked as exactly as one of meshes,
and an arm with nothing to check is refused (issue 40, class 1)."""
import itertools
import json
import re

import numpy as np
import pytest
import yaml

from hardening.common import invoke, refused
from tests.arm.common import ARM_MINI

PRIMITIVES = itertools.cycle(['<cylinder radius="0.045" length="0.16"/>', '<box size="0.09 0.09 0.16"/>',
                              '<sphere radius="0.06"/>'])
PATH = "x,y,z\n0.5,0,0.3\n0.4,0.2,0.3\n0.25,0.4,0.3\n0,0.5,0.3\n"


def _gen3_with(tmp_path, geometry) -> str:
    """The shipped Gen3 with every collision mesh replaced by geometry() (its visual meshes stay)."""
    from cobotplan.arm.model import SHIPPED, models_dir

    text = (models_dir() / SHIPPED["kinova_gen3"].relative_path).read_text()
    text = re.sub(r"(<collision>.*?<geometry>).*?(</geometry>)", lambda m: m[1] + geometry() + m[2], text, flags=re.S)
    urdf = tmp_path / "gen3_primitives.urdf"
    urdf.write_text(text)
    return str(urdf)


def _cell(tmp_path, urdf, obstacles=()):
    """ARM_MINI with the URDF given: the shipped Gen3's settings, spelled out as a custom URDF needs them."""
    arm = {"urdf": urdf, "tool_frame": "end_effector_link", "tool_offset_m": [0, 0, 0.13],
           "home": [0, 0.35, 3.1416, -2.0, 0, -0.8, 1.5708], "joint_acceleration_limit": 5.0}
    cell = {**ARM_MINI, "robot": {**ARM_MINI["robot"], "arm": arm}, "obstacles": list(obstacles)}
    path = tmp_path / "cell.yaml"
    path.write_text(yaml.safe_dump(cell))
    return path


@pytest.mark.parametrize("kind", ["Box", "Cylinder", "Sphere", "Capsule"])
def test_a_primitive_s_hull_holds_it_and_no_more_than_it_needs(kind, rng):
    import coal
    from scipy.spatial import ConvexHull

    from cobotplan.arm.model import primitive_hull

    shape, inside, volume = {
        "Box": (coal.Box(0.1, 0.2, 0.3), lambda p: np.all(np.abs(p) <= [0.05, 0.1, 0.15], axis=1), 0.006),
        "Cylinder": (coal.Cylinder(0.05, 0.4), lambda p: (np.hypot(p[:, 0], p[:, 1]) <= 0.05) & (np.abs(p[:, 2]) <= 0.2),
                     np.pi * 0.05**2 * 0.4),
        "Sphere": (coal.Sphere(0.07), lambda p: np.linalg.norm(p, axis=1) <= 0.07, 4 / 3 * np.pi * 0.07**3),
        "Capsule": (coal.Capsule(0.05, 0.4), lambda p: np.hypot(np.hypot(p[:, 0], p[:, 1]),
                                                                np.maximum(np.abs(p[:, 2]) - 0.2, 0)) <= 0.05,
                    np.pi * 0.05**2 * 0.4 + 4 / 3 * np.pi * 0.05**3),
    }[kind]
    hull = ConvexHull(primitive_hull(shape))
    points = rng.uniform(-0.3, 0.3, (400_000, 3))
    points = points[inside(points)]
    assert len(points) > 1000
    assert (hull.equations[:, :3] @ points.T + hull.equations[:, 3:4]).max() <= 1e-12   # every point inside
    assert volume <= hull.volume <= 1.03 * volume                                        # and tight


def test_links_of_primitives_are_checked_like_links_of_meshes(tmp_path):
    urdf = _gen3_with(tmp_path, lambda: next(PRIMITIVES))
    (tmp_path / "p.csv").write_text(PATH)
    res = invoke("profile", tmp_path / "p.csv", "--through", "--json", "--arm", _cell(tmp_path, urdf))
    arm = json.loads(res.output)["arm"]
    assert res.exit_code == 0 and arm["ok"] and 0 < arm["min_link_clearance_m"] < 1.0, arm   # not inf: checked
    # a post where the links pass, the tool clear of it: caught by the links' check
    post = {"shape": "cylinder", "name": "post", "center": [0.0, 0.0], "radius": 0.05, "z_min": 0.0, "z_max": 0.4,
            "margin": 0.0}
    res = invoke("profile", tmp_path / "p.csv", "--through", "--json", "--arm", _cell(tmp_path, urdf, [post]))
    arm = json.loads(res.output)["arm"]
    assert not arm["ok"] and any("link clearance" in f for f in arm["failures"]), arm


def test_an_arm_without_collision_geometry_is_refused(tmp_path):
    urdf = _gen3_with(tmp_path, lambda: "")
    text = re.sub(r"<collision>.*?</collision>", "", open(urdf).read(), flags=re.S)
    open(urdf, "w").write(text)
    refused(invoke("check", _cell(tmp_path, urdf)), "robot.arm.urdf", "no moving link has collision geometry")
