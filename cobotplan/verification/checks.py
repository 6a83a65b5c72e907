"""Independent re-check of setpoints, from their positions alone.

Finite differences over a stride of h periods are weighted means of the true
derivative (a B-spline kernel), so they never exceed its maximum: the check is
sound at jerk discontinuities, and the stride keeps float noise out of the
third differences.
"""
from dataclasses import dataclass, field

import numpy as np

from cobotplan.geometry.shapes import KeepOuts
from cobotplan.profile.limits import Limits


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
    period: float = 1e-9            # relative, on each time step
    stride: int = 10                # periods between samples of the a and j differences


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
        return [f"{c.name} {c.value:.6g} > {c.limit:.6g} {c.unit}" for c in self.checks if not c.ok]


def _diff(x: np.ndarray, h: int) -> np.ndarray:
    return (x[h:] - x[:-h]) if x.shape[0] > h else np.zeros((0,) + x.shape[1:])


def verify_setpoints(t: np.ndarray, xyz: np.ndarray, limits: Limits, keepouts: KeepOuts | None = None,
                     start=None, end=None, tol: Tolerances = Tolerances()) -> VerifyReport:
    dt = limits.dt
    checks: list[Check] = []
    steps = np.diff(t)
    period_err = float(np.max(np.abs(steps - dt)) / dt) if steps.size else 0.0
    checks.append(Check("time step = dt", period_err, tol.period, bool(steps.size and np.all(steps > 0)
                                                                      and period_err <= tol.period), "rel"))
    if start is not None:
        e = float(np.linalg.norm(xyz[0] - np.asarray(start)))
        checks.append(Check("start point", e, tol.endpoint_m, e <= tol.endpoint_m, "m"))
    if end is not None:
        e = float(np.linalg.norm(xyz[-1] - np.asarray(end)))
        checks.append(Check("end point", e, tol.endpoint_m, e <= tol.endpoint_m, "m"))
    chords = np.linalg.norm(np.diff(xyz, axis=0), axis=1)
    speed = chords / dt
    h = max(1, min(tol.stride, max(len(speed) // 4, 1)))
    acc_t = _diff(speed, h) / (h * dt)
    jerk_t = _diff(acc_t, h) / (h * dt)
    # centripetal: normal part of the second difference of positions over the stride
    if xyz.shape[0] > 2 * h:
        a_vec = (xyz[2 * h:] - 2 * xyz[h:-h] + xyz[: -2 * h]) / (h * dt) ** 2
        tangent = xyz[2 * h:] - xyz[: -2 * h]
        norm = np.linalg.norm(tangent, axis=1)
        moving = norm > 0
        tangent[moving] /= norm[moving, None]
        a_n = np.linalg.norm(a_vec - (a_vec * tangent).sum(axis=1)[:, None] * tangent, axis=1)
        a_n = np.where(moving, a_n, 0.0)
    else:
        a_n = np.zeros(0)
    sag = _chord_sagitta(xyz)

    def add(name, values, limit, rel, unit):
        peak = float(np.max(np.abs(values))) if np.size(values) else 0.0
        checks.append(Check(name, peak, limit * (1 + rel), peak <= limit * (1 + rel), unit))

    add("speed", speed, limits.v_max, tol.speed, "m/s")
    add("tangential acceleration", acc_t, limits.a_max, tol.tangential_acc, "m/s^2")
    add("tangential jerk", jerk_t, limits.j_max, tol.tangential_jerk, "m/s^3")
    add("centripetal acceleration", a_n, limits.a_max, tol.centripetal_acc, "m/s^2")
    add("chord error", sag, limits.chord_error, tol.chord_error, "m")
    clear: list[dict] = []
    if keepouts is not None and keepouts.shapes:
        clear = keepouts.clearance_report(xyz)
        worst = min(c["min_distance_m"] - c["margin_m"] for c in clear)
        checks.append(Check("clearance deficit", max(-worst, 0.0), tol.clearance_m, worst >= -tol.clearance_m, "m"))
    return VerifyReport(checks, clear)


def _chord_sagitta(xyz: np.ndarray) -> np.ndarray:
    """Deviation of the arc through three consecutive setpoints from its chords."""
    if xyz.shape[0] < 3:
        return np.zeros(0)
    a = xyz[1:-1] - xyz[:-2]
    b = xyz[2:] - xyz[1:-1]
    c = xyz[2:] - xyz[:-2]
    la, lb, lc = (np.linalg.norm(v, axis=1) for v in (a, b, c))
    area2 = np.linalg.norm(np.cross(a, b), axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        kappa = np.where(la * lb * lc > 0, 2 * area2 / (la * lb * lc), 0.0)
    chord = np.maximum(la, lb)
    return kappa * chord**2 / 8.0
