"""Forward kinematics against pinocchio's, IK against forward kinematics, at seeded random configurations."""
import numpy as np

from arm.common import PACE_M_S, gen3, pinocchio_tool_pose
from conftest import SUITE_SIZE
from cobotplan.arm.reach import reach_shell

CASES = max(SUITE_SIZE // 500, 5)   # 20 at the default suite size


def test_forward_kinematics_matches_pinocchio(rng):
    arm = gen3()
    for _ in range(CASES):
        q = rng.uniform(-2.0, 2.0, arm.dof)
        assert np.max(np.abs(arm.tool_pose(q) - pinocchio_tool_pose(q))) < 1e-12


def test_ik_reaches_random_points_of_the_shell_with_the_tool_down(rng):
    arm = gen3()
    shell = reach_shell(arm)
    solved = 0
    for _ in range(CASES):
        direction = rng.normal(size=3)
        direction[2] = abs(direction[2]) * 0.5       # the upper half, where a cell's points are
        direction /= np.linalg.norm(direction)
        target = np.array(shell.centre) + rng.uniform(shell.inner_m + 0.02, shell.outer_m - 0.02) * direction
        q, residual = arm.solve(target)
        pose = pinocchio_tool_pose(q)   # judged by the independent forward kinematics
        assert np.linalg.norm(pose[:3, 3] - target) < 1e-8, (target, residual)
        assert np.arccos(min(1.0, -pose[2, 2])) < 1e-6
        limited = arm.limited
        assert np.all(q[limited] >= arm.lower[limited] - 1e-12) and np.all(q[limited] <= arm.upper[limited] + 1e-12)
        solved += 1
    assert solved == CASES


def test_ik_refuses_a_point_beyond_reach():
    arm = gen3()
    shell = reach_shell(arm)
    far = np.array(shell.centre) + np.array([shell.outer_m + 0.2, 0.0, 0.0])
    _, residual = arm.solve(far)
    assert residual > 0.05


def test_tracking_stays_on_one_branch(rng):
    """A warm-started track along a line never flips: every step is small, the tool stays on the line."""
    arm = gen3()
    line = np.linspace([0.5, -0.2, 0.25], [0.2, 0.45, 0.3], 2000)
    q0, _ = arm.solve(line[0])
    joints, residuals, _ = arm.track(line, q0, PACE_M_S)
    assert residuals.max() < 1e-9
    assert np.abs(np.diff(joints, axis=0)).max() < 0.01
    poses = np.array([pinocchio_tool_pose(q)[:3, 3] for q in joints[::100]])
    assert np.max(np.linalg.norm(poses - line[::100], axis=1)) < 1e-8


def test_a_urdf_given_by_path_loads_with_its_package_meshes():
    """Another arm by path (the UR5 of the same package, its meshes named package://...): FK meets IK."""
    from cobotplan.arm.model import load_arm, models_dir
    from cobotplan.config.arm_schema import ArmConfig

    urdf = models_dir() / "ur_robot_model" / "ur5_gripper.urdf"
    arm = load_arm(ArmConfig(urdf=str(urdf), tool_frame="tool0", joint_acceleration_limit=3.0,
                             home=[0.0, -1.57, 1.57, -1.57, -1.57, 0.0]), None)
    assert arm.dof == 6 and arm.links
    target = np.array([0.4, 0.1, 0.3])
    q, residual = arm.solve(target)
    assert residual < 1e-9
    pose = arm.tool_pose(q)
    assert np.linalg.norm(pose[:3, 3] - target) < 1e-9 and -pose[2, 2] > 1 - 1e-12


def test_one_urdf_read_serves_every_cell_directory_and_base_pose(tmp_path, monkeypatch):
    """The URDF is read once per process; each cell's base pose is its own (the shared chain never moves)."""
    from cobotplan.arm import model
    from cobotplan.config.arm_schema import ArmConfig

    reads = []
    read = model._read_chain
    monkeypatch.setattr(model, "_CHAINS", {})
    monkeypatch.setattr(model, "_read_chain", lambda *a, **k: reads.append(a[0]) or read(*a, **k))
    moved = ArmConfig(urdf="kinova_gen3", base_pose={"xyz": [0.3, -0.2, 0.1], "rpy": [0.0, 0.0, 1.0]})
    arms = [model.load_arm(ArmConfig(urdf="kinova_gen3"), tmp_path / "a"), model.load_arm(moved, tmp_path / "b"),
            model.load_arm(ArmConfig(urdf="kinova_gen3"), None)]
    assert len(reads) == 1
    q = np.array([0.3, 0.5, 2.0, -1.5, 0.2, -0.6, 1.0])
    assert np.max(np.abs(arms[0].tool_pose(q) - pinocchio_tool_pose(q))) < 1e-12
    assert np.max(np.abs(arms[2].tool_pose(q) - arms[0].tool_pose(q))) == 0.0
    c, s = np.cos(1.0), np.sin(1.0)
    base = np.array([[c, -s, 0, 0.3], [s, c, 0, -0.2], [0, 0, 1, 0.1], [0, 0, 0, 1]])
    assert np.max(np.abs(arms[1].tool_pose(q) - base @ arms[0].tool_pose(q))) < 1e-12
