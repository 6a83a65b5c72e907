"""The arm follows a trajectory: IK at every setpoint, then every joint-space check at every setpoint.

`follow` solves the joints; `check_joints` judges joints against setpoints from their numbers alone
(forward kinematics, differences, link clearance), so `verify` runs the same checks on a joints file.
"""
import math
from dataclasses import dataclass, replace

import numpy as np

from cobotplan.arm.clearance import link_clearance
from cobotplan.arm.model import IK_TOLERANCE, Arm
from cobotplan.geometry.shapes import Shape
from cobotplan.verification.checks import Check


# the checks a slower motion along the same path can pass (planning.retime slows for them)
JOINT_SPEED_CHECK, JOINT_ACCELERATION_CHECK = "joint speed / limit", "joint acceleration / limit"
# the check another path can pass (planning.arm_repair searches for one)
LINK_CLEARANCE_CHECK = "link clearance shortfall"


@dataclass(frozen=True)
class JointTolerances:
    tool_position_m: float = 1e-8     # forward kinematics of the joints onto the setpoint
    tool_axis_rad: float = 1e-8       # the tool's z axis from straight down
    limit_rad: float = 1e-9           # joint position limits
    speed: float = 1e-3               # relative, on one-period differences
    acceleration: float = 1e-2        # relative, on two-period differences
    clearance_m: float = 1e-9


@dataclass(frozen=True)
class ArmReport:
    checks: list[Check]
    peak_speed_pct: float              # largest joint speed, as % of its limit
    peak_acceleration_pct: float
    min_manipulability: float
    min_link_clearance_m: float        # smallest link distance to a shape, less that shape's margin
    first_failure: str | None          # the setpoint, the joint and the limit of the earliest failure
    link_failure: str | None = None    # where a link enters a margin, if one does (first_failure may be another)

    @property
    def ok(self) -> bool:
        return all(c.ok for c in self.checks)

    def failures(self) -> list[str]:
        return [f"{c.name} {c.value:.6g} > {c.limit:.6g} {c.unit}" for c in self.checks if not c.ok]


@dataclass(frozen=True)
class JointMotion:
    joints: np.ndarray                 # (n, dof) rad, continuous joints unwrapped
    report: ArmReport


def follow(arm: Arm, t: np.ndarray, xyz: np.ndarray, shapes: tuple[Shape, ...], pace_m_s: float,
           q_start: np.ndarray | None = None, q_end: np.ndarray | None = None,
           rest: np.ndarray | None = None) -> JointMotion:
    """IK at every setpoint, each warm-started from the one before; the first from q_start (where the
    move before left the arm, at the same point) or else from the start point's pose (start_pose). With
    q_end, IK runs backward from the last setpoint instead, so the joints end exactly in q_end (where
    the next move starts); the checks judge them forward, as always. From q_start or q_end the null
    space pulls toward rest (None: home); from the start point's pose, toward that pose's rest; per metre
    at pace_m_s (Arm.track), so not at all where the tool stands. Give the move's speed limit as the pace:
    the joints' path then follows from the tool's path alone, and a slowed motion takes the same one."""
    if q_end is not None:
        joints = np.ascontiguousarray(arm.track(xyz[::-1], np.asarray(q_end, float), pace_m_s, rest=rest)[0][::-1])
    elif q_start is not None:
        joints, _, _ = arm.track(xyz, np.asarray(q_start, float), pace_m_s, rest=rest)
    else:
        pose = start_pose(arm, xyz[0], shapes)
        joints, _, _ = arm.track(xyz, pose.joints, pace_m_s, rest=pose.rest)
    return JointMotion(joints, check_joints(arm, t, joints, xyz, shapes))


def _first(mask: np.ndarray) -> int:
    return int(np.argmax(mask)) if mask.any() else -1


def check_joints(arm: Arm, t: np.ndarray, joints: np.ndarray, xyz: np.ndarray, shapes: tuple[Shape, ...],
                 tol: JointTolerances = JointTolerances()) -> ArmReport:
    joints = np.ascontiguousarray(joints, float)
    n = len(joints)
    names = arm.joint_names
    dt = float(np.median(np.diff(t))) if n > 1 else 1.0
    pos, zax, xax = arm.tool_points(joints)
    checks: list[Check] = []
    failures: list[tuple[int, str]] = []
    link_failure = None

    def add(name, values, limit, unit, what, offset=0):
        """values per setpoint (or (setpoint, joint)); the worst judged against limit. Row k of a difference
        belongs to setpoint k + offset (a step: the later setpoint)."""
        values = np.asarray(values, float)
        flat = values.max(axis=1) if values.ndim == 2 else values
        worst = float(np.nanmax(flat)) if flat.size else 0.0
        ok = bool(worst <= limit)
        checks.append(Check(name, worst, limit, ok, unit))
        if not ok:
            row = _first(flat > limit)
            k = row + offset
            joint = f"{names[int(np.argmax(values[row]))]} " if values.ndim == 2 else ""
            failures.append((k, f"setpoint {k} (t = {t[min(k, n - 1)]:.3f} s): {joint}{what} "
                                f"{flat[row]:.6g} > {limit:.6g} {unit}"))

    add("arm tool position", np.linalg.norm(pos - xyz, axis=1), tol.tool_position_m, "m", "tool point off by")
    add("arm tool axis", np.arctan2(np.hypot(zax[:, 0], zax[:, 1]), -zax[:, 2]), tol.tool_axis_rad, "rad",
        "tool axis off vertical by")
    lo, hi = arm.yaw_range
    if hi - lo < 2 * math.pi:
        yaw = arm.tool_yaw(xax)
        mid = 0.5 * (lo + hi)
        off = np.abs(np.arctan2(np.sin(yaw - mid), np.cos(yaw - mid))) - 0.5 * (hi - lo)
        add("arm tool yaw outside range", off, tol.tool_axis_rad, "rad", "tool yaw outside its range by")
    limited = arm.limited
    if limited.any():
        over = np.maximum(joints[:, limited] - arm.upper[limited], arm.lower[limited] - joints[:, limited])
        full = np.full((n, arm.dof), -np.inf)
        full[:, limited] = over
        add("joint position beyond limit", full, tol.limit_rad, "rad", "position beyond its limit by")
    peak_speed = peak_acc = 0.0
    if n > 1:
        step = np.abs(np.diff(joints, axis=0))
        add("joint step", step, arm.max_joint_step_rad, "rad", "step", offset=1)
        speed_ratio = step / dt / arm.speed_limit
        peak_speed = float(speed_ratio.max()) * 100
        add(JOINT_SPEED_CHECK, speed_ratio, 1 + tol.speed, "", "speed / limit", offset=1)
    if n > 1:
        # the arm starts and ends at rest, as the tool does: the first and last setpoints' second
        # differences count a step from and to rest (a null space still turning there would stop at once)
        from_rest = np.vstack([joints[:1], joints, joints[-1:]])
        acc_ratio = np.abs(np.diff(from_rest, 2, axis=0)) / dt**2 / arm.acceleration_limit
        peak_acc = float(acc_ratio.max()) * 100
        add(JOINT_ACCELERATION_CHECK, acc_ratio, 1 + tol.acceleration, "", "acceleration / limit")
    from cobotplan.arm import _kinematics

    manip = _kinematics.manipulabilities(joints, arm.placements, arm.axes, arm.tool, arm.fixed_yaw)
    add("manipulability shortfall", arm.min_manipulability - manip, 0.0, "m^3",
        "manipulability below the threshold by")
    links = link_clearance(arm, joints, shapes)
    ok = links.violations == 0 and links.min_clearance_m >= -tol.clearance_m
    checks.append(Check(LINK_CLEARANCE_CHECK, max(-links.min_clearance_m, 0.0), tol.clearance_m, ok, "m"))
    if not ok:
        first = links.first_violation if links.first_violation >= 0 else links.setpoint
        deepest = "" if first == links.setpoint else f" (deepest at setpoint {links.setpoint})"
        link_failure = (f"setpoint {first} (t = {t[first]:.3f} s): link {links.link} within {links.shape}'s "
                        f"margin by up to {-links.min_clearance_m:.4g} m{deepest}")
        failures.append((first, link_failure))
    first = min(failures)[1] if failures else None
    return ArmReport(checks, peak_speed, peak_acc, float(manip.min()) if n else math.nan, links.min_clearance_m,
                     first, link_failure)


@dataclass(frozen=True)
class PoseJump:
    """How far a joint must turn, the tool at rest, between one move's last setpoint and the next's first."""

    rad: float
    joint: str


def _joint_gap(arm: Arm, before: np.ndarray, after: np.ndarray) -> np.ndarray:
    """after - before per joint, a continuous joint the shorter way round."""
    gap = np.asarray(after, float) - np.asarray(before, float)
    return np.where(arm.limited, gap, np.angle(np.exp(1j * gap)))


def pose_jump(arm: Arm, before: np.ndarray, after: np.ndarray) -> PoseJump:
    """The largest joint change from the joints `before` to `after` (a continuous joint the shorter way round)."""
    gap = _joint_gap(arm, before, after)
    k = int(np.argmax(np.abs(gap)))
    return PoseJump(float(abs(gap[k])), arm.joint_names[k])


START_POSE_TRIES = 48      # IK solutions from scattered joints, where home's pose has a link in a margin
START_POSE_SCATTER_RAD = 1.0
START_POSE_SEED = 20261217  # the scatter's own Generator: the same poses in every process and run
# clearer than this counts alike, and the pose nearest home's wins: a margin is kept, and a pose far
# from every other move's is a long way round
START_POSE_ENOUGH_M = 0.03


@dataclass(frozen=True)
class StartPose:
    """The arm's pose at a move's start point: IK from home, tool down, where its links are clear;
    else, of the IK solutions from START_POSE_TRIES scattered starts, the one whose links keep farthest
    out of the margins (up to START_POSE_ENOUGH_M; then the nearest to home's pose). The IK's null space
    then pulls toward rest along the move: home, or a scattered pose itself (pulled toward home, the
    elbow would swing back to where home's pose put it)."""

    joints: np.ndarray
    clearance_m: float     # the links' least distance to a shape, less its margin (inf: no shapes)
    link: str | None       # the nearest link and shape
    shape: str | None
    from_home: bool        # the IK from home's pose (False: a scattered start's)
    tried: int             # the scattered starts solved (0: home's pose was clear)

    @property
    def rest(self) -> np.ndarray | None:
        """What the IK pulls toward along a move from here (None: home)."""
        return None if self.from_home else self.joints


_START_POSES: dict[tuple, StartPose] = {}
_SCATTERED: dict[tuple, tuple[StartPose, ...]] = {}
CACHE_ENTRIES = 4096   # per cache: a long batch of cells keeps its memory bounded


def _remember(cache: dict, key: tuple, value):
    if len(cache) > CACHE_ENTRIES:
        cache.clear()
    cache[key] = value
    return value


def _key(arm: Arm, point: np.ndarray, keep: tuple) -> tuple:
    return (arm.urdf_sha256, arm.tool_frame, arm.home.tobytes(), arm.base_xyz, arm.base_rpy, point.tobytes(), keep)


def _scattered(arm: Arm, point: np.ndarray, keep: tuple, key: tuple) -> tuple[StartPose, ...]:
    """The manipulable IK solutions at point from START_POSE_TRIES scattered starts (the same in every
    process: their own Generator), with their links' clearance, in the order the starts were drawn;
    solved once per key, for start_pose and other_start_poses alike."""
    if key in _SCATTERED:
        return _SCATTERED[key]
    rng = np.random.default_rng(START_POSE_SEED)
    out = []
    for _ in range(START_POSE_TRIES):
        scattered = arm.home + rng.normal(0.0, START_POSE_SCATTER_RAD, arm.dof)
        scattered[arm.limited] = np.clip(scattered[arm.limited], arm.lower[arm.limited], arm.upper[arm.limited])
        qk, residual = arm.solve(point, q0=scattered)
        if residual > 1e3 * IK_TOLERANCE or not _manipulable(arm, qk):
            continue
        clear = link_clearance(arm, qk[None, :], keep)
        out.append(StartPose(qk, clear.min_clearance_m, clear.link, clear.shape, False, START_POSE_TRIES))
    return _remember(_SCATTERED, key, tuple(out))


def start_pose(arm: Arm, point: np.ndarray, shapes: tuple[Shape, ...]) -> StartPose:
    from cobotplan.arm.clearance import link_shapes

    point = np.asarray(point, float)
    keep = link_shapes(shapes)
    key = _key(arm, point, keep)
    if key in _START_POSES:
        return _START_POSES[key]
    q, _ = arm.solve(point)
    links = link_clearance(arm, q[None, :], keep)
    found = StartPose(q, links.min_clearance_m, links.link, links.shape, True, 0)
    if links.min_clearance_m < 0:
        best_rank = (min(links.min_clearance_m, START_POSE_ENOUGH_M), 0.0)
        for pose in _scattered(arm, point, keep, key):
            rank = (min(pose.clearance_m, START_POSE_ENOUGH_M), -float(np.linalg.norm(_joint_gap(arm, q, pose.joints))))
            if rank > best_rank:
                best_rank, found = rank, pose
        found = replace(found, tried=START_POSE_TRIES)
    return _remember(_START_POSES, key, found)


# poses closer than this on every joint are one pose
SAME_POSE_RAD = 0.1


def other_start_poses(arm: Arm, point: np.ndarray, shapes: tuple[Shape, ...]) -> tuple[StartPose, ...]:
    """The poses with the tool at point, tool down, whose links are clear, other than start_pose's: one
    per distinct scattered IK solution, the clearest first. Where a link meets a shape along the
    motion from start_pose's, the elbow may pass the other side from one of these."""
    from cobotplan.arm.clearance import link_shapes

    point = np.asarray(point, float)
    keep = link_shapes(shapes)
    found = [start_pose(arm, point, shapes)]
    for pose in sorted(_scattered(arm, point, keep, _key(arm, point, keep)), key=lambda p: -p.clearance_m):
        if pose.clearance_m >= 0 and all(np.max(np.abs(_joint_gap(arm, f.joints, pose.joints))) >= SAME_POSE_RAD
                                         for f in found):
            found.append(pose)
    return tuple(found[1:])


def clear_poses(arm: Arm, point: np.ndarray, shapes: tuple[Shape, ...]) -> tuple[StartPose, ...]:
    """Every distinct pose with the tool at point whose links are clear: start_pose's (where clear), then
    other_start_poses, the clearest first."""
    own = start_pose(arm, point, shapes)
    return ((own,) if own.clearance_m >= 0 else ()) + other_start_poses(arm, point, shapes)


def _manipulable(arm: Arm, q: np.ndarray) -> bool:
    from cobotplan.arm import _kinematics

    m = _kinematics.manipulabilities(q[None, :], arm.placements, arm.axes, arm.tool, arm.fixed_yaw)[0]
    return bool(m >= arm.min_manipulability)


def start_pose_blocked(arm: Arm, point: np.ndarray, shapes: tuple[Shape, ...]) -> str | None:
    """Why no route from point can be followed: every pose `follow` can start a route in (start_pose)
    has a link inside a shape's margin. None: a pose is clear."""
    pose = start_pose(arm, point, shapes)
    if pose.clearance_m >= 0:
        return None
    return (f"at the start pose, link {pose.link} is within {pose.shape}'s margin by {-pose.clearance_m:.4g} m "
            f"(the clearest of home's IK pose and {pose.tried} others), whatever route follows")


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
