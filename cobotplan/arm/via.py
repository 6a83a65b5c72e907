"""Poses taken along a route, where a link must pass a shape, rather than at its start.

From any pose at the start point the IK's null space pulls toward that pose, and a post beside the
route can stay in the way of the upper arm whichever start pose is taken. A pose chosen where the route
passes the post can lead round it: IK from that pose backward to the start point gives the start pose,
and the route is followed forward from there, pulled toward the pose along it. (Two halves tracked apart
from the pose would meet with a kink: the null space's pull reverses there, a joint-acceleration spike
that no slowing removes.) Every clear pose at VIA_FRACTIONS of the route's length is screened by the
arm sweep's proxy on about VIA_SCREEN_SAMPLES of the setpoints; the shallowest come first.
"""
from dataclasses import dataclass

import numpy as np

from cobotplan.arm.poses import clear_poses
from cobotplan.arm.model import IK_TOLERANCE, Arm
from cobotplan.arm.sweep import ArmSweep
from cobotplan.geometry.shapes import Shape

VIA_FRACTIONS = (0.2, 0.35, 0.5, 0.65, 0.8)   # of the route's length
VIA_SCREEN_SAMPLES = 100
# a pose the screen finds this deep is not followed: the proxy pads every margin by SWEEP_PAD_M and can
# miss a contact by less than that, so at every setpoint its links are deeper than this less the pad
SCREEN_BLOCKED_M = 0.01


@dataclass(frozen=True)
class ViaPose:
    start: np.ndarray      # the pose at the start point that IK backward from `via` arrives in
    via: np.ndarray        # the pose along the route, which the IK's null space pulls toward
    fraction: float        # where along the route's length it was taken
    depth_m: float         # the screen: how deep the links go into the margins, plus any reach shortfall


def via_poses(arm: Arm, xyz: np.ndarray, s: np.ndarray, shapes: tuple[Shape, ...], pace_m_s: float) \
        -> tuple[ViaPose, ...]:
    """The clear poses at VIA_FRACTIONS of the route (setpoints xyz at arc length s), with their start
    poses and screened depths, the shallowest first; those deeper than SCREEN_BLOCKED_M left out. The IK
    pulls at pace_m_s, the move's speed limit (Arm.track)."""
    sweep = ArmSweep(arm, shapes, pace_m_s)
    found = []
    for fraction in VIA_FRACTIONS:
        via = setpoint_at(s, fraction)
        for pose in clear_poses(arm, xyz[via], shapes):
            start, depth = _screen(sweep, xyz, via, pose.joints)
            found.append(ViaPose(start, pose.joints, fraction, depth))
    return tuple(sorted((v for v in found if v.depth_m <= SCREEN_BLOCKED_M), key=lambda v: v.depth_m))


def pose_gap(arm: Arm, xyz: np.ndarray, s: np.ndarray, shapes: tuple[Shape, ...]) -> str | None:
    """Where along the route no pose of the arm tried keeps its links clear (the first of VIA_FRACTIONS
    with none): the tool cannot pass there whatever the start pose or the timing; None: each has one."""
    from cobotplan.arm.poses import START_POSE_TRIES

    for fraction in VIA_FRACTIONS:
        point = xyz[setpoint_at(s, fraction)]
        if not clear_poses(arm, point, shapes):
            x, y, z = point
            return (f"at {100 * fraction:.0f} % of the route, ({x:.3f}, {y:.3f}, {z:.3f}) m, no pose of the arm "
                    f"(IK from home and {START_POSE_TRIES} scattered starts) keeps its links clear")
    return None


def setpoint_at(s: np.ndarray, fraction: float) -> int:
    """The first setpoint at or past this fraction of the route's length."""
    return min(int(np.searchsorted(s, fraction * s[-1])), len(s) - 1)


def screened_depth(sweep: ArmSweep, xyz: np.ndarray, start: np.ndarray, rest: np.ndarray) -> float:
    """How deep the links go into the margins [m] (plus any reach shortfall) as the route's setpoints xyz
    are tracked from start, pulled toward rest, on about VIA_SCREEN_SAMPLES of them: the arm sweep's proxy,
    padded, so a pose it finds deeper than SCREEN_BLOCKED_M is blocked at every setpoint too."""
    stride = _stride(len(xyz))
    ahead = np.unique(np.r_[np.arange(0, len(xyz), stride), len(xyz) - 1])
    joints, residuals = sweep.track(xyz[ahead], start, rest, tolerance=IK_TOLERANCE)
    result = sweep.depth(joints, residuals)
    return result.worst_m + result.reach_m


def _stride(setpoints: int) -> int:
    """Every how many setpoints the screen takes one."""
    return max(setpoints // VIA_SCREEN_SAMPLES, 1)


def _screen(sweep: ArmSweep, xyz: np.ndarray, via: int, q_via: np.ndarray) -> tuple[np.ndarray, float]:
    back = np.unique(np.r_[np.arange(via, -1, -_stride(len(xyz))), 0])[::-1]   # from via to the first setpoint
    start = sweep.track(xyz[back], q_via, q_via, tolerance=IK_TOLERANCE)[0][-1]
    return start, screened_depth(sweep, xyz, start, q_via)
