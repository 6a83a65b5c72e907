"""The Gen3 of the shipped models, and an independent forward kinematics (pinocchio's own) to judge ours."""
from functools import lru_cache

import numpy as np

from cobotplan.arm.model import cached_arm
from cobotplan.config.arm_schema import ArmConfig
from cobotplan.config.cell_schema import CellConfig
from cobotplan.model.cell import build_cell

# A small cell the Gen3 reaches everywhere, tool pointing down; the coworker's area is in front.
ARM_MINI = {
    "name": "arm_mini",
    "robot": {"base": [0, 0, 0], "min_distance": 0.2, "max_reach": 1.0, "arm": {"urdf": "kinova_gen3"}},
    "obstacles": [{"shape": "box", "name": "block", "min": [0.3, 0.1, 0.0], "max": [0.4, 0.2, 0.2], "margin": 0.02}],
    "safety_areas": [{"shape": "box", "name": "coworker", "min": [-1.0, 0.7, 0.0], "max": [1.0, 1.0, 1.0],
                      "margin": 0.05}],
    "points": {"P": [0.5, 0.0, 0.3], "Q": [0.0, 0.5, 0.3], "R": [0.45, 0.3, 0.25]},
    "sequences": [{"name": "S", "safety_area": "coworker", "moves": [{"start": "P", "end": "Q"},
                                                                     {"start": "Q", "end": "R"}]}],
    "optimizer": {"iterations": 50, "colony_size": 8, "nelder_mead_evaluations": 50},
}


PACE_M_S = 0.2   # a pace for the IK's pull [m/s] (a move's speed limit)


def rest_to_rest(a, b, n: int) -> np.ndarray:
    """n points from a to b on a minimum-jerk profile: taken 1 ms apart, a motion at rest at both ends, as
    every move is."""
    u = np.linspace(0.0, 1.0, n)[:, None]
    s = u**3 * (10.0 - 15.0 * u + 6.0 * u**2)
    return np.asarray(a, float) + s * (np.asarray(b, float) - np.asarray(a, float))


def gen3():
    return cached_arm(ArmConfig(urdf="kinova_gen3"), None)


@lru_cache(maxsize=1)
def _pinocchio_model():
    import pinocchio as pin

    arm = gen3()
    model = pin.buildModelFromUrdf(str(arm.urdf))
    return model, model.createData()


def pinocchio_tool_pose(q: np.ndarray) -> np.ndarray:
    """The tool point's world pose by pinocchio's forward kinematics on the full URDF (gripper at rest)."""
    import pinocchio as pin

    arm = gen3()
    model, data = _pinocchio_model()
    config = pin.neutral(model)
    for angle, name in zip(q, arm.joint_names):
        joint = model.joints[model.getJointId(name)]
        if joint.nq == 2:   # continuous: cos, sin
            config[joint.idx_q:joint.idx_q + 2] = [np.cos(angle), np.sin(angle)]
        else:
            config[joint.idx_q] = angle
    pin.framesForwardKinematics(model, data, config)
    offset = np.eye(4)
    offset[:3, 3] = arm.tool_offset_m
    return data.oMf[model.getFrameId(arm.tool_frame)].homogeneous @ offset


def over_wrist_lamp(point) -> dict:
    """A lamp over a tool point, just above the gripper's envelope: tool down, the wrist is there whatever
    the elbow does, so every pose at the point has a link in its margin (the tool itself stays clear)."""
    from cobotplan.arm.reach import tool_envelope

    height = tool_envelope(gen3()).above_m + 0.07   # radius 0.03, margin 0.02, 2 cm to spare
    return {"shape": "sphere", "name": "lamp", "center": (np.asarray(point, float) + [0.0, 0.0, height]).tolist(),
            "radius": 0.03, "margin": 0.02}


def elbow_lamp() -> dict:
    """A lamp where the elbow passes halfway from ARM_MINI's P to Q, along the line from home's IK pose."""
    arm = gen3()
    line = np.linspace(ARM_MINI["points"]["P"], ARM_MINI["points"]["Q"], 400)
    joints, _, _ = arm.track(line, arm.solve(line[0])[0], PACE_M_S)
    elbow = arm.frames(joints[200:201])[0, 3, :3, 3]
    return {"shape": "sphere", "name": "lamp", "center": elbow.tolist(), "radius": 0.03, "margin": 0.02}


def elbow_lamp_cell():
    """ARM_MINI with the elbow lamp: the tool's line is clear, the arm's from its start pose is not."""
    return build_cell(CellConfig.model_validate({**ARM_MINI, "obstacles": ARM_MINI["obstacles"] + [elbow_lamp()]}))


# Found by `benchmarks/random_cells.py 4 211 --arm` (random3): the move sweeps across the front of the base
# from right to left, and post o2 (0.28 m out, 0.56 m tall) stands between the base and the route.
POSTS = {
    "name": "posts", "limits": {"v_max": 1.0, "a_max": 2.0, "j_max": 10.0},
    "robot": {"base": [0.0, 0.0, 0.0], "min_distance": 0.2, "max_reach": 1.1, "arm": {"urdf": "kinova_gen3"}},
    "bounds": {"x": [-0.2, 0.95], "y": [-0.75, 0.75], "z": [0.05, 0.75]},
    "obstacles": [
        {"shape": "sphere", "name": "o0", "center": [0.311, 0.079, 0.314], "radius": 0.047, "margin": 0.02},
        {"shape": "cylinder", "name": "o1", "center": [0.459, 0.147], "radius": 0.054, "z_min": 0.0, "z_max": 0.246,
         "margin": 0.02},
        {"shape": "cylinder", "name": "o2", "center": [0.28, 0.149], "radius": 0.063, "z_min": 0.0, "z_max": 0.562,
         "margin": 0.02}],
    "points": {"p1": [0.177, -0.488, 0.284], "p2": [0.386, 0.4, 0.331]},
    "sequences": [{"name": "R", "moves": [{"start": "p1", "end": "p2"}], "safety_area": "coworker"}],
    "safety_areas": [{"shape": "box", "name": "coworker", "min": [-0.2, 0.7, 0.0], "max": [1.0, 0.9, 1.0],
                      "margin": 0.05}],
}
# the roadmap's route there (its one corner passes in front of the sphere)
POSTS_ROUTE = np.array([[0.177, -0.488, 0.284], [0.48903960050494349, 0.043746562426334235, 0.35467636657214896],
                        [0.386, 0.4, 0.331]])
