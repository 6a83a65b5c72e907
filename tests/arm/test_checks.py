"""The joint-space checks catch what the tool-point checks cannot see."""
import numpy as np
import pytest

from arm.common import PACE_M_S, gen3, over_wrist_lamp, rest_to_rest
from cobotplan.arm.checks import check_joints
from cobotplan.arm.follow import follow
from cobotplan.arm.poses import START_POSE_TRIES, _SCATTERED, _START_POSES, start_pose, start_pose_blocked
from cobotplan.arm.clearance import link_clearance
from cobotplan.geometry.shapes import KeepOuts, Role, Shape, ShapeKind


def _timed(points: np.ndarray, dt: float = 1e-3) -> np.ndarray:
    return np.arange(len(points)) * dt


def test_a_clear_line_passes():
    arm = gen3()
    line = rest_to_rest([0.5, -0.2, 0.25], [0.2, 0.45, 0.3], 6000)
    motion = follow(arm, _timed(line), line, (), PACE_M_S)
    assert motion.report.ok, motion.report.failures()
    assert 0 < motion.report.peak_speed_pct < 100


def test_a_path_through_a_singularity_is_caught():
    """Over the base's axis, tool down, joints 1 and 7 line up: the task loses rank."""
    arm = gen3()
    line = rest_to_rest([0.3, 0.02, 0.45], [-0.3, 0.02, 0.45], 6000)
    report = follow(arm, _timed(line), line, (), PACE_M_S).report
    assert not report.ok
    failed = {c.name for c in report.checks if not c.ok}
    assert failed & {"manipulability shortfall", "joint speed / limit", "joint acceleration / limit", "joint step",
                     "arm tool position"}, failed
    assert report.first_failure and report.first_failure.startswith("setpoint ")


def test_a_link_in_the_safety_area_is_caught_while_the_tool_stays_outside():
    arm = gen3()
    line = rest_to_rest([0.5, -0.2, 0.25], [0.5, 0.2, 0.25], 3000)
    motion = follow(arm, _timed(line), line, (), PACE_M_S)
    frames = arm.frames(motion.joints)
    elbow = frames[len(frames) // 2, 3, :3, 3]      # joint_4's frame: the elbow, high above the tool
    area = Shape("coworker", ShapeKind.BOX, (*(elbow - 0.05), *(elbow + 0.05)), 0.05, Role.SAFETY_AREA)
    keep = KeepOuts((area,))
    assert keep.clearance(line).min() > 0.0, "the tool point itself stays clear of the area and its margin"
    report = check_joints(arm, _timed(line), motion.joints, line, (area,))
    assert not report.ok
    assert "link" in report.first_failure and "coworker" in report.first_failure
    assert report.min_link_clearance_m < 0


def test_joints_that_leave_the_setpoints_are_caught():
    arm = gen3()
    line = rest_to_rest([0.5, -0.2, 0.25], [0.2, 0.45, 0.3], 2000)
    motion = follow(arm, _timed(line), line, (), PACE_M_S)
    moved = motion.joints.copy()
    moved[700, 2] += 1e-4
    report = check_joints(arm, _timed(line), moved, line, ())
    position = next(c for c in report.checks if c.name == "arm tool position")
    assert not position.ok and position.value > 1e-5
    assert report.first_failure.startswith(("setpoint 699 ", "setpoint 700 "))


def test_joint_speed_beyond_the_limit_is_caught():
    arm = gen3()
    line = rest_to_rest([0.5, -0.2, 0.25], [0.2, 0.45, 0.3], 6000)
    motion = follow(arm, _timed(line), line, (), PACE_M_S)
    fast = _timed(line, 1e-3) / 20    # the same setpoints twenty times faster
    report = check_joints(arm, fast, motion.joints, line, ())
    assert not report.ok
    assert "speed / limit" in " ".join(report.failures())


@pytest.mark.parametrize("yaw", [0.5, (0.2, 0.3)])
def test_a_fixed_yaw_or_a_yaw_range_is_held_along_the_path(yaw):
    from cobotplan.arm.model import cached_arm
    from cobotplan.config.arm_schema import ArmConfig

    arm = cached_arm(ArmConfig(urdf="kinova_gen3", tool_yaw_rad=yaw), None)
    line = rest_to_rest([0.5, -0.2, 0.25], [0.2, 0.45, 0.3], 4000)
    motion = follow(arm, _timed(line), line, (), PACE_M_S)
    assert motion.report.ok, motion.report.failures()
    _, _, x_axes = arm.tool_points(motion.joints)
    yaws = arm.tool_yaw(x_axes)
    lo, hi = (yaw, yaw) if isinstance(yaw, float) else yaw
    assert yaws.min() >= lo - 1e-8 and yaws.max() <= hi + 1e-8


def test_a_link_failure_names_the_first_setpoint_inside_a_margin_and_the_deepest():
    arm = gen3()
    line = rest_to_rest([0.5, -0.2, 0.25], [0.5, 0.2, 0.25], 3000)
    motion = follow(arm, _timed(line), line, (), PACE_M_S)
    elbow = arm.frames(motion.joints)[2000, 3, :3, 3]
    area = Shape("coworker", ShapeKind.SPHERE, (*elbow, 0.02), 0.03, Role.SAFETY_AREA)
    report = check_joints(arm, _timed(line), motion.joints, line, (area,))
    first = int(report.first_failure.split()[1])
    inside = [link_clearance(arm, motion.joints[k:k + 1], (area,)).min_clearance_m < 0 for k in (first - 1, first)]
    assert inside == [False, True]   # the setpoint before is clear: it is the first, not the deepest
    assert "deepest at setpoint" in report.first_failure


def _elbow_sphere(arm, start):
    elbow = arm.frames(arm.solve(start)[0][None, :])[0, 3, :3, 3]
    return Shape("pillar", ShapeKind.SPHERE, (*elbow, 0.03), 0.02, Role.OBSTACLE)


def test_a_start_pose_with_the_elbow_in_a_margin_is_swung_clear_with_the_tool_where_it_was():
    arm = gen3()
    start = np.array([0.5, -0.2, 0.25])
    pillar = _elbow_sphere(arm, start)
    home_pose = arm.solve(start)[0]
    assert link_clearance(arm, home_pose[None, :], (pillar,)).min_clearance_m < 0
    pose = start_pose(arm, start, (pillar,))
    assert not pose.from_home and pose.tried == START_POSE_TRIES
    assert np.abs(pose.joints - home_pose).max() > 0.1
    assert link_clearance(arm, pose.joints[None, :], (pillar,)).min_clearance_m >= 0   # coal's exact hulls
    tool = arm.tool_pose(pose.joints)
    assert np.linalg.norm(tool[:3, 3] - start) < 1e-8 and tool[2, 2] < -1 + 1e-12   # same point, tool down
    assert start_pose_blocked(arm, start, (pillar,)) is None
    _START_POSES.clear()   # a fresh process chooses the same pose
    _SCATTERED.clear()
    assert np.array_equal(start_pose(arm, start, (pillar,)).joints, pose.joints)
    far = Shape("pillar", ShapeKind.SPHERE, (-0.5, -0.5, 0.2, 0.03), 0.02, Role.OBSTACLE)
    clear = start_pose(arm, start, (far,))
    assert clear.from_home and clear.tried == 0 and np.array_equal(clear.joints, home_pose)


def test_a_start_pose_every_pose_of_which_has_a_link_in_a_margin_is_named():
    arm = gen3()
    start = np.array([0.5, -0.2, 0.25])
    lamp = over_wrist_lamp(start)
    over_wrist = Shape("lamp", ShapeKind.SPHERE, (*lamp["center"], lamp["radius"]), lamp["margin"], Role.OBSTACLE)
    why = start_pose_blocked(arm, start, (over_wrist,))
    assert why is not None and "start pose" in why and "lamp" in why and f"{START_POSE_TRIES} others" in why


def test_a_path_followed_backward_ends_in_the_pose_given_and_passes_forward():
    arm = gen3()
    line = rest_to_rest([0.5, -0.2, 0.25], [0.2, 0.45, 0.3], 6000)
    q_end = arm.solve(line[-1], q0=arm.home + np.array([0.0, 0.0, 0.6, 0.0, 0.0, 0.0, 0.0]))[0]
    forward = follow(arm, _timed(line), line, (), PACE_M_S)
    assert np.abs(forward.joints[-1] - q_end).max() > 0.1   # forward, the arm would end elsewhere
    backward = follow(arm, _timed(line), line, (), PACE_M_S, q_end=q_end)
    assert np.abs(backward.joints[-1] - q_end).max() < 1e-3   # the IK from q_end: one pull step at most
    assert backward.report.ok, backward.report.failures()
    again = check_joints(arm, _timed(line), backward.joints, line, ())
    assert again.ok and np.linalg.norm(arm.tool_points(backward.joints)[0] - line, axis=1).max() < 1e-8


def test_the_pull_acts_per_metre_so_a_motion_sampled_twice_as_finely_takes_the_same_poses():
    """The same motion at half the period: every other setpoint is one of the first's, and the arm is in
    the same pose there (the screens and the sweep follow a few of a path's setpoints and rely on it).
    From a pose far from home the pull turns the elbow by tenths of a radian along the line."""
    arm = gen3()
    a, b = [0.5, -0.2, 0.25], [0.2, 0.45, 0.3]
    start = arm.solve(a, q0=arm.home + np.array([0.0, 0.0, 0.8, 0.0, 0.0, 0.0, 0.0]))[0]
    coarse = rest_to_rest(a, b, 3001)
    fine = rest_to_rest(a, b, 6001)
    assert np.allclose(fine[::2], coarse)
    q_coarse = follow(arm, _timed(coarse), coarse, (), PACE_M_S, q_start=start).joints
    q_fine = follow(arm, _timed(fine, 5e-4), fine, (), PACE_M_S, q_start=start).joints
    assert np.abs(q_coarse[-1] - start).max() > 0.1     # the pull moved the arm
    assert np.abs(q_fine[::2] - q_coarse).max() < 1e-3


def test_the_arm_rests_where_the_tool_does_and_a_start_at_speed_is_caught():
    arm = gen3()
    line = rest_to_rest([0.5, -0.2, 0.25], [0.2, 0.45, 0.3], 4000)
    start = arm.solve(line[0], q0=arm.home + np.array([0.0, 0.0, 0.8, 0.0, 0.0, 0.0, 0.0]))[0]
    motion = follow(arm, _timed(line), line, (), PACE_M_S, q_start=start)   # pulled toward home all the way
    assert motion.report.ok, motion.report.failures()
    ends = np.abs(np.r_[motion.joints[1] - motion.joints[0], motion.joints[-1] - motion.joints[-2]]) / 1e-3
    assert ends.max() < 1e-4    # rad/s: no joint still turning when the tool stops
    at_speed = np.linspace([0.5, -0.2, 0.25], [0.2, 0.45, 0.3], 4000)   # the tool already moving at setpoint 0
    report = follow(arm, _timed(at_speed), at_speed, (), PACE_M_S).report
    assert not report.ok and report.first_failure.startswith("setpoint 0 ") and "acceleration" in report.first_failure
