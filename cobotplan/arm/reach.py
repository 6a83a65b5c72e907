"""Where the tool point can go with the tool pointing down: a shell the search reads as two shapes.

Pointing down, the tool point hangs a fixed distance below the wrist, so the tool points the arm
reaches form (about) a shell around a centre on the base's vertical axis. The shell's radii are found
by IK along rays from that centre (marching out and in until IK, a joint limit or the manipulability
threshold fails), and the shell kept is the one every ray reaches: an inner bound, so the search never
counts on a point the arm cannot take. The exact check at every setpoint still decides.
"""
import math
from dataclasses import dataclass

import numpy as np

from cobotplan.arm.model import IK_TOLERANCE, Arm

RAY_ELEVATIONS_DEG = tuple(range(-40, 51, 10))
RAY_STEP_M = 0.005
# kept inside the radii the rays found, so a point on the shell is not on the edge of reach
SHELL_INSET_M = 0.01


# Near the base's vertical axis joint 1 must turn fast for any sideways motion of the tool.
AXIS_KEEPOUT_M = 0.22


@dataclass(frozen=True)
class ToolEnvelope:
    """A vertical cylinder around the tool axis that holds every link fixed to the last joint (the gripper, the
    bracelet): with the tool pointing down and any yaw, those links stay inside it."""

    radius_m: float
    below_m: float    # how far the links reach below the tool point
    above_m: float    # and above it


def tool_envelope(arm: Arm) -> ToolEnvelope:
    last = arm.dof - 1
    to_tool = np.linalg.inv(arm.tool)
    radius, below, above = 0.0, 0.0, 0.0
    for link in arm.links:
        if link.joint != last:
            continue
        in_joint = link.vertices @ link.placement[:3, :3].T + link.placement[:3, 3]
        v = in_joint @ to_tool[:3, :3].T + to_tool[:3, 3]     # tool frame: z along the tool, pointing down
        radius = max(radius, float(np.max(np.hypot(v[:, 0], v[:, 1]))))
        below, above = max(below, float(np.max(v[:, 2]))), max(above, float(np.max(-v[:, 2])))
    return ToolEnvelope(radius, below, above)


@dataclass(frozen=True)
class ReachShell:
    centre: tuple[float, float, float]
    inner_m: float
    outer_m: float


def _feasible(arm: Arm, q: np.ndarray, residual: float) -> bool:
    if residual > 1e3 * IK_TOLERANCE:
        return False
    if np.any(q[arm.limited] < arm.lower[arm.limited] + 1e-6) or np.any(q[arm.limited] > arm.upper[arm.limited] - 1e-6):
        return False
    from cobotplan.arm import _kinematics

    # the position and tilt task (the shell is for any yaw)
    return _kinematics.manipulabilities(q[None, :], arm.placements, arm.axes, arm.tool, False)[0] >= \
        arm.min_manipulability


def _centre(arm: Arm) -> np.ndarray:
    """On the base's vertical axis, the wrist's height less the wrist-to-tool drop, with the arm at home
    and the tool pointing down."""
    base = arm.placements[0][:3, 3]
    q, _ = arm.solve(arm.tool_pose(arm.home)[:3, 3])
    frames = arm.frames(q)[0]
    shoulder = frames[1][:3, 3] if arm.dof > 1 else frames[0][:3, 3]
    wrist = frames[max(arm.dof - 2, 0)][:3, 3]
    drop = wrist[2] - frames[-1][2, 3]
    return np.array([base[0], base[1], shoulder[2] - drop])


def _ray(arm: Arm, centre: np.ndarray, direction: np.ndarray, r0: float) -> tuple[float, float] | None:
    q, residual = arm.solve(centre + r0 * direction)
    if not _feasible(arm, q, residual):
        return None
    ends = []
    for sign in (1.0, -1.0):
        r, qk = r0, q
        while 0.0 < r < 2.5:
            step = r + sign * RAY_STEP_M
            qn, res = arm.solve(centre + step * direction, q0=qk, iterations=60)
            if not _feasible(arm, qn, res):
                break
            r, qk = step, qn
        ends.append(r)
    return ends[1], ends[0]


_SHELLS: dict[str, ReachShell] = {}


def _shell(arm: Arm) -> ReachShell:
    centre = _centre(arm)
    inner, outer = 0.0, math.inf
    for elevation in RAY_ELEVATIONS_DEG:
        e = math.radians(elevation)
        direction = np.array([math.cos(e), 0.0, math.sin(e)])
        found = None
        for r0 in (0.45, 0.35, 0.55, 0.3, 0.6):
            found = _ray(arm, centre, direction, r0)
            if found:
                break
        if found is None:
            continue
        inner, outer = max(inner, found[0]), min(outer, found[1])
    return ReachShell(tuple(float(c) for c in centre), inner + SHELL_INSET_M, outer - SHELL_INSET_M)


def reach_shell(arm: Arm) -> ReachShell:
    """Computed once per arm and process."""
    key = arm.urdf_sha256 + repr((arm.base_xyz, arm.base_rpy, arm.tool.tolist(), arm.home.tolist(),
                                  arm.min_manipulability, arm.yaw_range))
    if key not in _SHELLS:
        _SHELLS[key] = _shell(arm)
    return _SHELLS[key]


def ik_reach(arm: Arm, point: np.ndarray) -> float:
    """How far the point is out of reach with the tool pointing down (0: reachable) [m]."""
    q, residual = arm.solve(point)
    pos = arm.tool_pose(q)[:3, 3]
    if residual <= 1e3 * IK_TOLERANCE:
        return 0.0
    return float(max(np.linalg.norm(pos - point), residual))


ROUTE_SAMPLE_M = 0.01
ROUTE_PACE_M_S = 0.1   # a strong pull toward home: a tenth of a second's worth per 1 cm sample


def route_reach(arm: Arm, route: np.ndarray) -> float:
    """How far a polyline route gets out of reach, tool pointing down (0: IK follows it) [m]: IK tracked
    along samples every ROUTE_SAMPLE_M from its start."""
    pieces = [route[:1]]
    for a, b in zip(route[:-1], route[1:]):
        n = max(2, int(np.ceil(np.linalg.norm(b - a) / ROUTE_SAMPLE_M)) + 1)
        pieces.append(a + np.linspace(0, 1, n)[1:, None] * (b - a))
    samples = np.vstack(pieces)
    q0, _ = arm.solve(samples[0])
    joints, residuals, _ = arm.track(samples, q0, ROUTE_PACE_M_S)
    pos, zax, _ = arm.tool_points(joints)
    short = np.linalg.norm(pos - samples, axis=1)
    tilted = np.arctan2(np.hypot(zax[:, 0], zax[:, 1]), -zax[:, 2]) > 1e-6
    short[tilted & (short < 1e-6)] = 1e-6   # reached with the tool tilted: out of reach, by a hair
    return float(short.max()) if short.max() > 1e-6 else 0.0


@dataclass(frozen=True)
class JointTimeFloor:
    """No motion of the arm moves the tool distance_m in less than seconds."""

    seconds: float
    bound: str       # "speed" or "acceleration": which joint limit sets the floor


def joint_time_floor(arm: Arm, distance_m: float) -> JointTimeFloor:
    """A lower bound on the time any rest-to-rest joint motion takes to move the tool distance_m.

    A revolute joint moves the tool at most its lever arm times its travel, and no lever arm is longer
    than the chain from the first joint to the tool point; so some joint travels at least
    distance / (dof * chain), which takes it at least that over its speed limit and twice the root of it
    over its acceleration limit. Far below any real motion's time: it is there to refuse limits off by
    orders of magnitude before a run spends minutes on them."""
    chain = float(sum(np.linalg.norm(p[:3, 3]) for p in arm.placements[1:]) + np.linalg.norm(arm.tool[:3, 3]))
    travel = distance_m / (arm.dof * max(chain, 1e-9))
    by_speed = travel / arm.speed_limit
    by_acceleration = 2.0 * np.sqrt(travel / arm.acceleration_limit)
    j = int(np.argmin(np.maximum(by_speed, by_acceleration)))   # the joint that could do it fastest
    if by_speed[j] >= by_acceleration[j]:
        return JointTimeFloor(float(by_speed[j]), "speed")
    return JointTimeFloor(float(by_acceleration[j]), "acceleration")
