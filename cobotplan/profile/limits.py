"""The tool's kinematic limits: plain checked data that the core receives."""
from dataclasses import dataclass, fields

import numpy as np

# A trajectory holds at most this many setpoints (33 min at 1 kHz; its CSV about 0.3 GB).
MAX_SETPOINTS = 2 * 10**6
# A limit a profile shape does not keep (trapezoidal: jerk; rectangular: acceleration and jerk). Finite, so
# the kernels' arithmetic stays finite; read as unbounded from UNBOUNDED_FROM on, far below it, so that
# the limits of a time stretch (a / k^2, j / k^3) still read as unbounded.
UNBOUNDED = 1e300
UNBOUNDED_FROM = 1e200


def unbounded(limit: float) -> bool:
    """A limit that stands for none (UNBOUNDED, or a stretch of it)."""
    return limit >= UNBOUNDED_FROM


@dataclass(frozen=True)
class Limits:
    """Tangential and centripetal limits of the tool path, SI units.

    v_max [m/s], a_max [m/s^2], j_max [m/s^3], chord_error [m] per interpolation
    period, dt [s] the interpolation (controller) period.
    """

    v_max: float = 0.1
    a_max: float = 0.1
    j_max: float = 0.15
    chord_error: float = 2.5e-6
    dt: float = 0.001

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
                raise ValueError(f"{f.name} must be a finite number > 0, got {value!r}")

    def as_array(self) -> np.ndarray:
        """Order expected by the compiled kernels."""
        return np.array([self.v_max, self.a_max, self.j_max, self.chord_error, self.dt])

    def replace(self, **changes) -> "Limits":
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update({k: v for k, v in changes.items() if v is not None})
        return Limits(**values)

    def stretched(self, k: float) -> "Limits":
        """The limits of the same motion slowed as a uniform time stretch by k: v / k, a / k^2, j / k^3."""
        return self.replace(v_max=self.v_max / k, a_max=self.a_max / k**2, j_max=self.j_max / k**3)


@dataclass(frozen=True)
class SpeedCaps:
    """A speed cap along a path besides the tool's limits (a constraint turned into a cap per sample, as
    toppra does): v_m_s [m/s] at the path parameters u (increasing), linear between; the profiler's
    V_lim is the lower of the two."""

    u: np.ndarray
    v_m_s: np.ndarray

    def __post_init__(self):
        u, v = np.asarray(self.u, dtype=float), np.asarray(self.v_m_s, dtype=float)
        if u.ndim != 1 or u.shape != v.shape or u.size < 2:
            raise ValueError(f"caps need as many speeds as parameters, at least 2; got {u.shape} and {v.shape}")
        if not (np.all(np.isfinite(u)) and np.all(np.diff(u) > 0)):
            raise ValueError("cap parameters must be finite and increasing")
        if not (np.all(np.isfinite(v)) and np.all(v > 0)):
            raise ValueError(f"caps must be finite speeds > 0 m/s, got a smallest of {v.min()!r}")
        object.__setattr__(self, "u", u)
        object.__setattr__(self, "v_m_s", v)

    def scaled(self, factor: float) -> "SpeedCaps":
        return SpeedCaps(self.u, self.v_m_s * factor)


def kernel_limits(limits: Limits, caps: SpeedCaps | None = None) -> np.ndarray:
    """The array the compiled kernels take: the five limits, then (with caps) their count, parameters and speeds."""
    if caps is None:
        return limits.as_array()
    return np.concatenate([limits.as_array(), [float(caps.u.size)], caps.u, caps.v_m_s])
