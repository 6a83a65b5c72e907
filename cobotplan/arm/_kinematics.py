"""Compiled kinematics of a serial chain of revolute joints: forward kinematics, the tool task's
Jacobian and a damped least-squares IK that tracks setpoints from a warm start.

The chain: joint i's frame is parent @ placements[i] @ Rot(axes[i], q[i]); the tool point frame is
the last joint's frame @ tool. The tool task holds the tool point on the target and the tool's z axis
pointing down; with a yaw range narrower than a turn it also holds the tool's x axis within yaw +- yaw_half
about the vertical (a fixed yaw: yaw_half 0).
"""
import math

import numpy as np

from cobotplan._jit import njit


@njit(cache=True)
def _rotation_into(axis, angle, R):
    """R[:3, :3] = the rotation by angle about the unit axis (R may be a 4x4 transform)."""
    c, s = math.cos(angle), math.sin(angle)
    x, y, z = axis[0], axis[1], axis[2]
    C = 1.0 - c
    R[0, 0] = c + x * x * C
    R[0, 1] = x * y * C - z * s
    R[0, 2] = x * z * C + y * s
    R[1, 0] = y * x * C + z * s
    R[1, 1] = c + y * y * C
    R[1, 2] = y * z * C - x * s
    R[2, 0] = z * x * C - y * s
    R[2, 1] = z * y * C + x * s
    R[2, 2] = c + z * z * C


@njit(cache=True)
def _compose(A, B, out):
    """out = A @ B for 4x4 rigid transforms (last row 0 0 0 1)."""
    for r in range(3):
        for c in range(4):
            v = A[r, 0] * B[0, c] + A[r, 1] * B[1, c] + A[r, 2] * B[2, c]
            if c == 3:
                v += A[r, 3]
            out[r, c] = v
    out[3, 0] = out[3, 1] = out[3, 2] = 0.0
    out[3, 3] = 1.0


@njit(cache=True)
def frames_into(q, placements, axes, tool, out):
    """World frames into out (n + 1, 4, 4): every joint's frame after its rotation, then the tool point's."""
    n = q.shape[0]
    T = np.eye(4)
    P = np.empty((4, 4))
    rot = np.eye(4)
    for i in range(n):
        _compose(T, placements[i], P)
        _rotation_into(axes[i], q[i], rot)
        _compose(P, rot, out[i])
        T = out[i]
    _compose(T, tool, out[n])


@njit(cache=True)
def joint_frames(q, placements, axes, tool):
    out = np.empty((q.shape[0] + 1, 4, 4))
    frames_into(q, placements, axes, tool, out)
    return out


@njit(cache=True)
def tool_pose(q, placements, axes, tool):
    return joint_frames(q, placements, axes, tool)[q.shape[0]]


@njit(cache=True)
def _task(q, placements, axes, tool, target, yaw, fixed_yaw, yaw_half=0.0):
    """Error e and Jacobian J of the tool task (rows: position 3, axis tilt 2, and yaw when it is held: the
    error is how far the yaw is outside yaw +- yaw_half)."""
    n = q.shape[0]
    F = joint_frames(q, placements, axes, tool)
    p = F[n, :3, 3]
    rows = 6 if fixed_yaw else 5
    J = np.empty((rows, n))
    e = np.empty(rows)
    for i in range(n):   # scalars, not arrays: this runs for every joint at every IK iteration
        z0 = F[i, 0, 0] * axes[i, 0] + F[i, 0, 1] * axes[i, 1] + F[i, 0, 2] * axes[i, 2]
        z1 = F[i, 1, 0] * axes[i, 0] + F[i, 1, 1] * axes[i, 1] + F[i, 1, 2] * axes[i, 2]
        z2 = F[i, 2, 0] * axes[i, 0] + F[i, 2, 1] * axes[i, 1] + F[i, 2, 2] * axes[i, 2]
        r0, r1, r2 = p[0] - F[i, 0, 3], p[1] - F[i, 1, 3], p[2] - F[i, 2, 3]
        J[0, i] = z1 * r2 - z2 * r1
        J[1, i] = z2 * r0 - z0 * r2
        J[2, i] = z0 * r1 - z1 * r0
        J[3, i] = z0
        J[4, i] = z1
        if fixed_yaw:
            J[5, i] = z2
    for d in range(3):
        e[d] = target[d] - p[d]
    J = np.ascontiguousarray(J)
    # tilt: rotation taking the tool's z axis onto -z (world), as a rotation vector's x and y parts
    zt = F[n, :3, 2]
    # zt x (0, 0, -1) = (-zt_y, zt_x, 0)
    e[3] = -zt[1]
    e[4] = zt[0]
    if fixed_yaw:
        xt = F[n, :3, 0]
        current = math.atan2(xt[1], xt[0])
        off = math.atan2(math.sin(current - yaw), math.cos(current - yaw))
        e[5] = min(max(off, -yaw_half), yaw_half) - off
    return e, J, F


# IK's Newton step: clipped to this on any joint, so the linearisation holds far from the target (a cold
# start); damped least squares, damped harder while the residual is above IK_NEAR_M (no wild steps near a
# singular pose), lightly once close (fast convergence)
IK_MAX_STEP_RAD = 0.2
IK_NEAR_M = 1e-2
IK_DAMPING_FAR, IK_DAMPING_NEAR = 1e-2, 1e-6


@njit(cache=True)
def manipulability(J):
    return math.sqrt(max(np.linalg.det(J @ J.T), 0.0))


@njit(cache=True)
def _step(q, e, J, pull, damping):
    """Damped least squares on the task, plus `pull` projected onto the task's null space."""
    rows = J.shape[0]
    A = J @ J.T
    for k in range(rows):
        A[k, k] += damping * damping
    dq = J.T @ np.linalg.solve(A, e)
    if pull is not None:
        Jp = J.T @ np.linalg.solve(A, J @ pull)
        dq += pull - Jp
    return dq


@njit(cache=True)
def _pull(q, home, lower, upper, limited, gain):
    """Toward home (continuous joints: sin of the gap, smooth through the antipode, where a wrapped gap would
    flip the pull and jerk the joint) and away from the limits."""
    g = np.empty(q.shape[0])
    for i in range(q.shape[0]):
        d = home[i] - q[i]
        if not limited[i]:
            d = math.sin(d)
        g[i] = d
        if limited[i]:
            mid, half = 0.5 * (lower[i] + upper[i]), 0.5 * (upper[i] - lower[i])
            u = (q[i] - mid) / half
            g[i] -= 2.0 * u * u * u   # grows steeply near a limit
    return gain * g


@njit(cache=True)
def solve(q0, target, yaw, fixed_yaw, placements, axes, tool, home, lower, upper, limited,
          pull_gain, max_pull, tolerance, max_iterations, yaw_half=0.0):
    """IK from q0. Returns (q, residual norm, manipulability at q)."""
    q = q0.copy()
    residual = math.inf
    for it in range(max_iterations):
        e, J, F = _task(q, placements, axes, tool, target, yaw, fixed_yaw, yaw_half)
        residual = math.sqrt(np.sum(e * e))
        if residual < tolerance and it > 0:
            return q, residual, manipulability(J)
        pull = None
        if it == 0 and pull_gain > 0.0:
            pull = _pull(q, home, lower, upper, limited, pull_gain)
            biggest = np.max(np.abs(pull))
            if biggest > max_pull:
                pull *= max_pull / biggest
        dq = _step(q, e, J, pull, IK_DAMPING_NEAR if residual < IK_NEAR_M else IK_DAMPING_FAR)
        biggest = np.max(np.abs(dq))
        if biggest > IK_MAX_STEP_RAD:
            dq *= IK_MAX_STEP_RAD / biggest
        q += dq
        for i in range(q.shape[0]):   # a limited joint never leaves its range
            if limited[i]:
                q[i] = min(max(q[i], lower[i]), upper[i])
    e, J, F = _task(q, placements, axes, tool, target, yaw, fixed_yaw, yaw_half)
    return q, math.sqrt(np.sum(e * e)), manipulability(J)


@njit(cache=True)
def track(q_start, targets, yaws, fixed_yaw, placements, axes, tool, home, lower, upper, limited,
          pull_per_m, max_pull_per_m, tolerance, max_iterations, yaw_half=0.0):
    """IK at every target, each warm-started from the previous solution (one continuous branch); q_start
    is at targets[0]. The null space pulls toward home by pull_per_m (at most max_pull_per_m rad on a
    joint) per metre the tool moves between targets: the joints' path follows from the tool's path alone,
    whatever its timing, and the joints rest wherever the tool does.

    Returns joints (n, dof), residuals (n,) and manipulability (n,)."""
    n, dof = targets.shape[0], q_start.shape[0]
    joints = np.empty((n, dof))
    residuals = np.empty(n)
    manip = np.empty(n)
    q = q_start.copy()
    for k in range(n):
        moved = 0.0
        if k > 0:
            moved = math.sqrt(np.sum((targets[k] - targets[k - 1]) ** 2))
        q, r, m = solve(q, targets[k], yaws[k], fixed_yaw, placements, axes, tool, home, lower, upper, limited,
                        pull_per_m * moved, max_pull_per_m * moved, tolerance, max_iterations, yaw_half)
        joints[k] = q
        residuals[k] = r
        manip[k] = m
    return joints, residuals, manip


@njit(cache=True)
def tool_points(joints, placements, axes, tool):
    """Tool point position (n, 3) and tool z axis (n, 3) and x axis (n, 3) at every row of joints."""
    n = joints.shape[0]
    pos, zax, xax = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3))
    for k in range(n):
        T = tool_pose(joints[k], placements, axes, tool)
        pos[k] = T[:3, 3]
        zax[k] = T[:3, 2]
        xax[k] = T[:3, 0]
    return pos, zax, xax


@njit(cache=True)
def all_frames(joints, placements, axes, tool):
    """Every joint frame at every row: (n, dof + 1, 4, 4)."""
    n, dof = joints.shape
    out = np.empty((n, dof + 1, 4, 4))
    for k in range(n):
        out[k] = joint_frames(joints[k], placements, axes, tool)
    return out


@njit(cache=True)
def manipulabilities(joints, placements, axes, tool, fixed_yaw):
    """sqrt(det(J J^T)) of the tool task at every row of joints."""
    out = np.empty(joints.shape[0])
    origin = np.zeros(3)
    for k in range(joints.shape[0]):
        e, J, F = _task(joints[k], placements, axes, tool, origin, 0.0, fixed_yaw)
        out[k] = manipulability(J)
    return out
