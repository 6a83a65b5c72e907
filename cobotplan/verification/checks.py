"""Independent re-check of setpoints, from their positions alone.

Finite differences over a stride of h periods are weighted means of the true
derivative (a B-spline kernel), so they never exceed its maximum: the check is
sound at jerk discontinuities. Two strides are judged: one period (nothing
between setpoints can hide, such as a doubled row) and a coarse stride that
keeps float noise far below the limits. Every bound adds the float noise its
differences can carry at the file's period and coordinates, so the verdict
means the same at every dt the config accepts.
"""
from dataclasses import dataclass, field

import numpy as np

from cobotplan.geometry.shapes import KeepOuts
from cobotplan.profile.limits import Limits, unbounded

EPS = np.finfo(float).eps


CLEARANCE_CHECK = "clearance deficit"


@dataclass(frozen=True)
class Tolerances:
    """Relative slack for finite differences (the issue allows at most 2 %)."""

    speed: float = 1e-3
    tangential_acc: float = 1e-2
    tangential_jerk: float = 2e-2
    centripetal_acc: float = 1e-2
    chord_error: float = 1e-2
    clearance_m: float = 1e-9       # absolute, on the signed distance minus margin
    endpoint_m: float = 1e-9
    period: float = 1e-9            # relative, on each time step and on t[0]
    stride: int = 10                # the coarse stride, periods (raised where noise needs it)
    noise_factor: float = 4.0       # float noise bound = factor x the worst-case rounding sum
    coarse_noise_share: float = 1e-2  # the coarse stride keeps noise under this share of a limit
    arc_rel: float = 1e-6           # s column against the summed chords (chords are shorter than arcs)


@dataclass(frozen=True)
class Motion:
    """The s, v, a, j columns of a trajectory (the controller may read them as feed-forward)."""

    s: np.ndarray
    v: np.ndarray
    a: np.ndarray
    j: np.ndarray


def motion_of(traj) -> Motion:
    return Motion(traj.s, traj.v, traj.a, traj.j)


@dataclass(frozen=True)
class Check:
    name: str
    value: float
    limit: float
    ok: bool
    unit: str


@dataclass(frozen=True)
class VerifyReport:
    checks: list[Check]
    clearances: list[dict] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return all(c.ok for c in self.checks)

    def failures(self) -> list[str]:
        """Each failed check with its value and limit; a clearance deficit names the shapes it is in."""
        out = []
        for c in self.checks:
            if not c.ok:
                entered = [x["name"] for x in self.clearances if not x["ok"]] if c.name == CLEARANCE_CHECK else []
                out.append(f"{c.name} {c.value:.6g} > {c.limit:.6g} {c.unit}"
                           + (f" in {', '.join(entered)}" if entered else ""))
        return out


def _diff(x: np.ndarray, h: int) -> np.ndarray:
    return (x[h:] - x[:-h]) if x.shape[0] > h else np.zeros((0,) + x.shape[1:])


@dataclass(frozen=True)
class _Noise:
    """Worst-case float noise of the differences, from the rounding of positions (eps x coordinate)."""

    position_m: float
    dt: float
    factor: float

    def speed(self) -> float:
        return self.factor * 2 * self.position_m / self.dt

    def acc(self, h: int) -> float:
        return self.factor * 4 * self.position_m / (h * self.dt**2)

    def jerk(self, h: int) -> float:
        return self.factor * 8 * self.position_m / (h**2 * self.dt**3)

    def centripetal(self, h: int) -> float:
        return self.factor * 4 * self.position_m / (h * self.dt) ** 2


def coarse_stride(noise: _Noise, limits: Limits, tol: Tolerances, samples: int) -> int:
    """The smallest stride >= tol.stride whose jerk noise is a small share of j_max."""
    need = np.sqrt(noise.factor * 8 * noise.position_m / (tol.coarse_noise_share * limits.j_max * noise.dt**3))
    return int(max(1, min(max(tol.stride, int(np.ceil(need))), max(samples // 4, 1))))


def _tangential(speed: np.ndarray, dt: float, h: int) -> tuple[np.ndarray, np.ndarray]:
    acc = _diff(speed, h) / (h * dt)
    return acc, _diff(acc, h) / (h * dt)


def _centripetal(xyz: np.ndarray, dt: float, h: int) -> np.ndarray:
    """Normal part of the second difference of positions over the stride."""
    if xyz.shape[0] <= 2 * h:
        return np.zeros(0)
    a_vec = (xyz[2 * h:] - 2 * xyz[h:-h] + xyz[: -2 * h]) / (h * dt) ** 2
    tangent = xyz[2 * h:] - xyz[: -2 * h]
    norm = np.linalg.norm(tangent, axis=1)
    moving = norm > 0
    tangent[moving] /= norm[moving, None]
    a_n = np.linalg.norm(a_vec - (a_vec * tangent).sum(axis=1)[:, None] * tangent, axis=1)
    return np.where(moving, a_n, 0.0)


def _peak(values) -> float:
    return float(np.max(np.abs(values))) if np.size(values) else 0.0


def verify_setpoints(t: np.ndarray, xyz: np.ndarray, limits: Limits, keepouts: KeepOuts | None = None,
                     start=None, end=None, tol: Tolerances = Tolerances(), motion: Motion | None = None,
                     bounds: np.ndarray | None = None) -> VerifyReport:
    """Every check at every setpoint; bounds ((3, 2) [m], where given): the box every setpoint stays in."""
    dt = limits.dt
    t, xyz = np.asarray(t, dtype=float), np.asarray(xyz, dtype=float)
    checks: list[Check] = []

    def bound(name, peak, limit, unit):
        checks.append(Check(name, peak, limit, bool(peak <= limit), unit))

    steps = np.diff(t)
    period_err = float(np.max(np.abs(steps - dt)) / dt) if steps.size else 0.0
    # t = k dt is rounded to its own magnitude: a long motion's steps carry eps * t / dt of noise
    period_tol = tol.period + tol.noise_factor * 2 * EPS * (float(np.max(np.abs(t))) if t.size else 0.0) / dt
    checks.append(Check("time step = dt", period_err, period_tol, bool(steps.size and np.all(steps > 0)
                                                                      and period_err <= period_tol), "rel"))
    bound("t starts at 0", abs(float(t[0])) / dt if t.size else np.inf, tol.period, "periods")
    if start is not None:
        bound("start point", float(np.linalg.norm(xyz[0] - np.asarray(start))), tol.endpoint_m, "m")
    if end is not None:
        bound("end point", float(np.linalg.norm(xyz[-1] - np.asarray(end))), tol.endpoint_m, "m")
    noise = _Noise(EPS * max(float(np.max(np.abs(xyz))) if xyz.size else 0.0, 1.0), dt, tol.noise_factor)
    chords = np.linalg.norm(np.diff(xyz, axis=0), axis=1)
    speed = chords / dt
    bound("speed", _peak(speed), limits.v_max * (1 + tol.speed) + noise.speed(), "m/s")
    # at rest at both ends: the first and last period move no further than the limits allow from rest
    from_rest = min(limits.v_max * dt, limits.a_max * dt**2 / 2, limits.j_max * dt**3 / 6)
    rest_limit = from_rest * (1 + tol.tangential_jerk) / dt + noise.speed()
    bound("at rest at the start", float(speed[0]) if speed.size else 0.0, rest_limit, "m/s")
    bound("at rest at the end", float(speed[-1]) if speed.size else 0.0, rest_limit, "m/s")
    coarse = coarse_stride(noise, limits, tol, len(speed))
    for h in sorted({1, coarse}):
        acc_t, jerk_t = _tangential(speed, dt, h)
        label = f" (stride {h})"
        bound("tangential acceleration" + label, _peak(acc_t), limits.a_max * (1 + tol.tangential_acc)
              + noise.acc(h), "m/s^2")
        bound("tangential jerk" + label, _peak(jerk_t), limits.j_max * (1 + tol.tangential_jerk) + noise.jerk(h),
              "m/s^3")
        bound("centripetal acceleration" + label, _peak(_centripetal(xyz, dt, h)),
              limits.a_max * (1 + tol.centripetal_acc) + noise.centripetal(h), "m/s^2")
    sag = _chord_sagitta(xyz, noise)
    bound("chord error", _peak(sag), limits.chord_error * (1 + tol.chord_error) + 2 * noise.position_m, "m")
    if motion is not None:
        checks += _motion_checks(chords, sag, motion, limits, tol, noise)
    if bounds is not None and xyz.size:
        b = np.asarray(bounds, dtype=float)
        outside = float(np.max(np.maximum(b[:, 0] - xyz, xyz - b[:, 1])))
        bound("outside the bounds", max(outside, 0.0), tol.endpoint_m, "m")
    clear: list[dict] = []
    if keepouts is not None and keepouts.shapes:
        clear = keepouts.clearance_report(xyz)
        worst = min(c["min_distance_m"] - c["margin_m"] for c in clear)
        checks.append(Check(CLEARANCE_CHECK, max(-worst, 0.0), tol.clearance_m, worst >= -tol.clearance_m, "m"))
    return VerifyReport(checks, clear)


def verify_trajectory(traj, limits: Limits, keepouts: KeepOuts | None = None, start=None, end=None,
                      bounds: np.ndarray | None = None) -> VerifyReport:
    """A Trajectory in memory: its positions and its s, v, a, j columns, as `verify` reads them on disk."""
    return verify_setpoints(traj.t, traj.xyz, limits, keepouts, start, end, motion=motion_of(traj), bounds=bounds)


def _motion_checks(chords: np.ndarray, sag: np.ndarray, m: Motion, limits: Limits, tol: Tolerances,
                   noise: _Noise) -> list[Check]:
    """The s, v, a, j columns agree with the positions and with each other, to what one period of the
    limits can explain (a central difference differs from the value by at most a period's change)."""
    dt = limits.dt
    out = []
    s, v, a, j = (np.asarray(x, dtype=float) for x in (m.s, m.v, m.a, m.j))
    if not (s.size == v.size == a.size == j.size == chords.size + 1):
        return [Check("s, v, a, j columns: one value per setpoint", abs(s.size - chords.size - 1), 0, False, "rows")]
    arc = np.concatenate([[0.0], np.cumsum(chords)])
    out.append(Check("s column: starts at 0", abs(float(s[0])), 1e-12, abs(float(s[0])) <= 1e-12, "m"))
    # a chord is shorter than its arc by about 8 sag^2 / (3 chord): allow twice what the sagitta explains
    bent = np.zeros(chords.size)
    if sag.size:
        local = np.maximum(np.concatenate([sag[:1], sag]), np.concatenate([sag, sag[-1:]]))
        bent = 2 * 8 * local**2 / (3 * np.maximum(chords, 1e-300))
    allowed = (tol.arc_rel + noise.factor * EPS) * np.abs(s) + np.concatenate([[0.0], np.cumsum(np.minimum(bent, chords))]) \
        + noise.factor * noise.position_m * np.arange(s.size)  # every chord carries its ends' rounding
    excess = (np.abs(s - s[0] - arc) - allowed).clip(min=0.0)
    out.append(Check("s column: arc length of the positions", _peak(excess), 0.0, _peak(excess) <= 0.0, "m"))
    v_err = np.abs(v[1:-1] - (s[2:] - s[:-2]) / (2 * dt)) if s.size > 2 else np.zeros(0)
    v_lim = min(limits.v_max, limits.a_max * dt, limits.j_max * dt**2) * (1 + tol.speed) + noise.speed()
    out.append(Check("v column: speed of s", _peak(v_err), v_lim, _peak(v_err) <= v_lim, "m/s"))
    ends = max(abs(float(v[0])), abs(float(v[-1])))
    out.append(Check("v column: at rest at both ends", ends, v_lim, ends <= v_lim, "m/s"))
    if not unbounded(limits.a_max):  # a shape that limits acceleration writes a meaningful a column
        a_err = np.abs(a[1:-1] - (v[2:] - v[:-2]) / (2 * dt)) if v.size > 2 else np.zeros(0)
        a_lim = min(2 * limits.a_max, limits.j_max * dt) * (1 + tol.tangential_acc) + noise.acc(1)
        out.append(Check("a column: rate of v", _peak(a_err), a_lim, _peak(a_err) <= a_lim, "m/s^2"))
    if not unbounded(limits.j_max):
        # j only against its limit: between two setpoints the profile may switch jerk twice (a phase
        # shorter than a period), so the rate of a cannot pin j down; a is checked against v above
        peak_j = _peak(j)
        out.append(Check("j column: within j_max", peak_j, limits.j_max * (1 + tol.tangential_jerk),
                         peak_j <= limits.j_max * (1 + tol.tangential_jerk), "m/s^3"))
    return out


def _chord_sagitta(xyz: np.ndarray, noise: _Noise | None = None) -> np.ndarray:
    """Deviation of the arc through three consecutive setpoints from its chords.

    The cross product of the two chords carries the positions' rounding; at a reversal (the chord
    between the outer points almost nil) that noise alone made a straight path off the origin bend:
    the cross product is taken less its rounding bound."""
    if xyz.shape[0] < 3:
        return np.zeros(0)
    a = xyz[1:-1] - xyz[:-2]
    b = xyz[2:] - xyz[1:-1]
    c = xyz[2:] - xyz[:-2]
    la, lb, lc = (np.linalg.norm(v, axis=1) for v in (a, b, c))
    area2 = np.linalg.norm(np.cross(a, b), axis=1)
    if noise is not None:   # each chord's coordinates are off by up to 2 roundings
        area2 = np.maximum(area2 - noise.factor * 2 * noise.position_m * (la + lb), 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        kappa = np.where(la * lb * lc > 0, 2 * area2 / (la * lb * lc), 0.0)
    chord = np.maximum(la, lb)
    return kappa * chord**2 / 8.0
