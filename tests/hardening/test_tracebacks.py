"""Inputs that gave a traceback where one line and exit 2 are promised (issue 40, class 8)."""
import json
import shutil
import struct

import pytest
import yaml

from hardening.common import invoke, optimised_mini, refused
from tests.arm.common import ARM_MINI


def _arm_cell(tmp_path, urdf: str, **arm) -> str:
    cell = {**ARM_MINI, "robot": {**ARM_MINI["robot"], "arm": {"urdf": urdf, **arm}}}
    path = tmp_path / "cell.yaml"
    path.write_text(yaml.safe_dump(cell))
    return path


@pytest.mark.parametrize("urdf, needle", [("x" * 5000, "cannot be looked up"), ("/proc/self/mem", "cannot be read")])
def test_a_urdf_that_cannot_be_looked_up_or_read_is_one_line(tmp_path, urdf, needle):
    for command in ("check", "optimize"):
        refused(invoke(command, _arm_cell(tmp_path, urdf), "-o", tmp_path / "out") if command == "optimize"
                else invoke(command, _arm_cell(tmp_path, urdf)), "robot.arm.urdf", needle)
    assert not (tmp_path / "out").exists()


def test_a_flat_collision_mesh_is_named_in_one_line(tmp_path):
    """A one-triangle mesh has no hull (Qhull refuses it): the link is named."""
    corners = [(0, 0, 0), (0.1, 0, 0), (0, 0.1, 0)]
    (tmp_path / "flat.stl").write_bytes(b"\0" * 80 + struct.pack("<I", 1) + struct.pack("<3f", 0, 0, 1)
                                        + b"".join(struct.pack("<3f", *c) for c in corners) + b"\0\0")
    joint = ('<joint name="j{k}" type="revolute"><parent link="{a}"/><child link="{b}"/><origin xyz="{xyz}"/>'
             '<axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>')
    (tmp_path / "flat.urdf").write_text(
        '<robot name="flat"><link name="base_link"/><link name="link1"><collision><geometry>'
        '<mesh filename="flat.stl"/></geometry></collision></link><link name="tool"/>'
        + joint.format(k=1, a="base_link", b="link1", xyz="0 0 0.3") + joint.format(k=2, a="link1", b="tool", xyz="0.3 0 0")
        + "</robot>")
    line = refused(invoke("check", _arm_cell(tmp_path, "flat.urdf", tool_frame="tool", tool_offset_m=[0, 0, 0],
                                             home=[0, 0])), "robot.arm.urdf", "link1")
    assert "no volume" in line


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    return optimised_mini(tmp_path_factory.mktemp("summaries"), "--no-figures")


@pytest.mark.parametrize("field, value", [("moves", [1, 2]), ("moves", {"S1-2": "x"}), ("cell_hash", 5),
                                          ("cell_file", [1]), ("moves", {"S1-2": {"trajectory": 3}})])
def test_verify_and_animate_check_summary_json_s_types(results, tmp_path, field, value):
    broken = tmp_path / "r"
    shutil.copytree(results, broken)
    summary = json.loads((broken / "summary.json").read_text())
    (broken / "summary.json").write_text(json.dumps({**summary, field: value}))
    refused(invoke("verify", broken), "summary.json", field)
    refused(invoke("animate", broken, "-o", tmp_path / "page.html"), "summary.json", field)
    assert not (tmp_path / "page.html").exists()


def test_animate_names_a_joints_file_cut_short(tmp_path):
    cell = tmp_path / "arm.yaml"
    cell.write_text(yaml.safe_dump(ARM_MINI))
    out = tmp_path / "out"
    assert invoke("optimize", cell, "-o", out, "--no-figures").exit_code == 0
    joints = out / "joints" / "S1-2.csv"
    lines = joints.read_text().splitlines()
    joints.write_text("\n".join(lines[: len(lines) // 2]) + "\n")
    refused(invoke("animate", out, "-o", tmp_path / "page.html"), "S1-2.csv", "fewer rows than its trajectory")
