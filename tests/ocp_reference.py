"""An independent reference for what a move can take at best: the minimum-time optimal control of a point
under the profiler's limit model, solved by direct collocation (CasADi, IPOPT). Shared by the tests and
the benchmarks.

The tool moves at speed sigma along a heading (yaw and pitch about a pole the path's tangents are nearly
perpendicular to); the controls are the tangential jerk u and the headings' rates per metre, which give
the curvature kappa. Limits, as the profiler applies them (NOTES.md Eq. 3): sigma <= v_max,
|sigma'| <= a_max, |u| <= j_max, centripetal acceleration sigma^2 kappa <= a_max (and the chord error's
cap), centripetal jerk sigma^3 kappa^2 <= j_max. The path stays in the search bounds and clear of the
move's keep-outs by their margins at every node. The arm's joints are not modelled.

A solve is local: started from a trajectory it finds a nearby optimum, so callers start it from several.
Between the nodes the path is not checked, so the time is, if anything, optimistic.
"""
from dataclasses import dataclass

import numpy as np

SMOOTH_M2 = 1e-10   # added under the square roots of the distances, so that IPOPT sees smooth functions
CURVATURE_MAX = 1000.0  # [1/m] per heading rate: a 1 mm radius, tighter than any limit allows in motion
# a start from a feasible trajectory stays near it: IPOPT would otherwise push it off the bounds it touches
WARM_START = {"bound_push": 1e-8, "bound_frac": 1e-8, "mu_init": 1e-4}
PITCH_MAX = 1.4         # [rad] the headings' pole is singular at +-pi/2


@dataclass(frozen=True)
class OcpResult:
    time_s: float
    converged: bool
    status: str            # IPOPT's return status
    xyz: np.ndarray        # (nodes, 3) [m]
    speed: np.ndarray      # (nodes,) [m/s]

    @property
    def length_m(self) -> float:
        return float(np.linalg.norm(np.diff(self.xyz, axis=0), axis=1).sum())


@dataclass(frozen=True)
class Guess:
    """A timed trajectory to start from (setpoints t, xyz, speed, tangential acc and jerk)."""

    t: np.ndarray
    xyz: np.ndarray
    v: np.ndarray
    a: np.ndarray
    j: np.ndarray

    @classmethod
    def from_csv(cls, path) -> "Guess":
        d = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)  # t,x,y,z,s,v,a,j
        return cls(d[:, 0], d[:, 1:4], d[:, 5], d[:, 6], d[:, 7])

    def frame(self) -> np.ndarray:
        """Rows e1, e2, e3: e3 (the pole of the heading angles) is the direction the path's tangents are
        most nearly perpendicular to, so that the pitch stays away from its singularity at +-90 deg."""
        d = np.diff(self.xyz, axis=0)
        d = d[np.linalg.norm(d, axis=1) > 0]
        rows = np.linalg.svd(d / np.linalg.norm(d, axis=1)[:, None], full_matrices=True)[2]
        return rows if np.linalg.det(rows) > 0 else rows * np.array([[1.0], [1.0], [-1.0]])

    def headings(self, frame: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Yaw and pitch of the tangent in `frame` per setpoint; at rest, those of the nearest motion."""
        d = np.gradient(self.xyz, self.t, axis=0) @ frame.T
        norm = np.linalg.norm(d, axis=1)
        idx = np.flatnonzero(norm > 1e-6 * max(norm.max(), 1e-300))
        nearest = idx[np.clip(np.searchsorted(idx, np.arange(len(norm))), 0, len(idx) - 1)]
        unit = d[nearest] / norm[nearest, None]
        return np.unwrap(np.arctan2(unit[:, 1], unit[:, 0])), np.arcsin(np.clip(unit[:, 2], -1.0, 1.0))


def _distance(ca, kind, prm, x, y, z):
    """Signed distance to one keep-out shape (geometry/_sdf.py's, written in CasADi), elementwise."""
    from cobotplan.geometry.kinds import ShapeKind

    def norm(*parts):
        return ca.sqrt(sum(p ** 2 for p in parts) + SMOOTH_M2)

    if kind == ShapeKind.SPHERE:
        return norm(x - prm[0], y - prm[1], z - prm[2]) - prm[3]
    if kind == ShapeKind.BOX:
        q = [ca.fmax(prm[0] - x, x - prm[3]), ca.fmax(prm[1] - y, y - prm[4]), ca.fmax(prm[2] - z, z - prm[5])]
        return norm(*(ca.fmax(qi, 0) for qi in q)) + ca.fmin(ca.fmax(q[0], ca.fmax(q[1], q[2])), 0)
    if kind == ShapeKind.CYLINDER:
        dr = norm(x - prm[0], y - prm[1]) - prm[2]
        dz = ca.fmax(prm[3] - z, z - prm[4])
        return norm(ca.fmax(dr, 0), ca.fmax(dz, 0)) + ca.fmin(ca.fmax(dr, dz), 0)
    return prm[3] - norm(x - prm[0], y - prm[1], z - prm[2])  # REACH: positive inside the reach


def _normal_acc_limit(limits) -> float:
    """The chord error caps the speed on a bend like a centripetal acceleration (profile/_vlimit.py)."""
    return min(limits.a_max, 8.0 * limits.chord_error / limits.dt ** 2)


def _tangential_limits(opti, limits, speed, acc, jerk) -> None:
    opti.subject_to(opti.bounded(0, speed, limits.v_max))
    opti.subject_to(opti.bounded(-limits.a_max, acc, limits.a_max))
    opti.subject_to(opti.bounded(-limits.j_max, jerk, limits.j_max))
    for row in (0, -1):  # at rest at both ends
        opti.subject_to(speed[row] == 0)
        opti.subject_to(acc[row] == 0)


def _solve(opti, total, xyz, speed, warm: bool, max_iter: int) -> OcpResult:
    """Run IPOPT (warm: it keeps to the start; otherwise its default, which pushes it inside every bound
    first) and read the result, converged or not. `xyz` maps the solved values to the nodes' points."""
    opti.solver("ipopt", {"print_time": False},
                {"max_iter": max_iter, **(WARM_START if warm else {}), "print_level": 0, "sb": "yes", "tol": 1e-8})
    try:
        sol, converged = opti.solve(), True
    except RuntimeError:
        sol, converged = opti.debug, False
    return OcpResult(time_s=float(sol.value(total)), converged=converged,
                     status=str(opti.stats().get("return_status", "unknown")),
                     xyz=xyz(sol), speed=np.asarray(sol.value(speed)))


def minimum_time(move, bounds, guess: Guess, nodes: int = 300, max_iter: int = 3000,
                 warm: bool = True) -> OcpResult:
    """The minimum time of `move` (a cobotplan Move) within `bounds` (the cell's BoundsConfig), from `guess`."""
    import casadi as ca

    lim = move.limits
    n = nodes
    tk = np.linspace(0.0, guess.t[-1], n)
    frame = guess.frame()
    yaw0, pitch0 = (np.interp(tk, guess.t, h) for h in guess.headings(frame))

    def rate(values):  # d/ds of a resampled heading, clipped where the guess is nearly at rest
        speed = np.maximum(np.interp(tk, guess.t, guess.v), 1e-3)
        return np.clip(np.gradient(values, tk) / speed, -CURVATURE_MAX, CURVATURE_MAX)

    opti = ca.Opti()
    total = opti.variable()
    p = opti.variable(n, 3)
    yaw, pitch, k_yaw, k_pitch = opti.variable(n), opti.variable(n), opti.variable(n), opti.variable(n)
    sigma, acc, jerk = opti.variable(n), opti.variable(n), opti.variable(n)
    h = total / (n - 1)
    axes = ca.DM(frame)

    def rates(lo, hi):
        s, cy, sy = sigma[lo:hi], ca.cos(yaw[lo:hi]), ca.sin(yaw[lo:hi])
        cp, sp = ca.cos(pitch[lo:hi]), ca.sin(pitch[lo:hi])
        velocity = ca.repmat(s, 1, 3) * (ca.horzcat(cp * cy, cp * sy, sp) @ axes)
        return ca.horzcat(velocity, s * k_yaw[lo:hi], s * k_pitch[lo:hi], acc[lo:hi], jerk[lo:hi])

    state = ca.horzcat(p, yaw, pitch, sigma, acc)
    opti.subject_to(state[1:, :] == state[:-1, :] + h / 2 * (rates(0, n - 1) + rates(1, n)))
    curv2 = (k_yaw * ca.cos(pitch)) ** 2 + k_pitch ** 2
    opti.subject_to(opti.bounded(-PITCH_MAX, pitch, PITCH_MAX))
    for k in (k_yaw, k_pitch):  # at rest nothing else bounds them
        opti.subject_to(opti.bounded(-CURVATURE_MAX, k, CURVATURE_MAX))
    _tangential_limits(opti, lim, sigma, acc, jerk)
    opti.subject_to(sigma ** 4 * curv2 <= _normal_acc_limit(lim) ** 2)
    opti.subject_to(sigma ** 3 * curv2 <= lim.j_max)
    for d, (lo, hi) in enumerate((bounds.x, bounds.y, bounds.z)):
        opti.subject_to(opti.bounded(lo, p[:, d], hi))
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    for shape in move.keepouts.shapes:
        opti.subject_to(_distance(ca, shape.kind, shape.params, x, y, z) >= shape.margin)
    for row, point in ((0, move.start), (n - 1, move.end)):
        opti.subject_to(p[row, :] == ca.DM(np.asarray(point, float)).T)
    opti.subject_to(total >= 1e-3)
    opti.minimize(total)

    opti.set_initial(total, guess.t[-1])
    opti.set_initial(p, np.column_stack([np.interp(tk, guess.t, col) for col in guess.xyz.T]))
    for var, values in ((yaw, yaw0), (pitch, np.clip(pitch0, -PITCH_MAX, PITCH_MAX)),
                        (k_yaw, rate(yaw0)), (k_pitch, rate(pitch0))):
        opti.set_initial(var, values)
    for var, values in ((sigma, guess.v), (acc, guess.a), (jerk, guess.j)):
        opti.set_initial(var, np.interp(tk, guess.t, values))
    return _solve(opti, total, lambda sol: np.asarray(sol.value(p)), sigma, warm, max_iter)


# a node counts as clear down to this depth: the smoothed distances overstate a corner's by up to 1e-5 m
CLEAR_TOLERANCE_M = 2e-5


def best_of(move, bounds, guesses, nodes: int = 300) -> OcpResult | None:
    """The fastest converged solve, clear of the keep-outs at its nodes, over the guesses (None: none).
    Each starts warm; where that ends slower than its guess or unusable, a cold start is tried too."""
    def usable(res):
        return res.converged and bool(np.all(move.keepouts.clearance(res.xyz) >= -CLEAR_TOLERANCE_M))

    found = []
    for guess in guesses:
        res = minimum_time(move, bounds, guess, nodes)
        found.append(res)
        if not usable(res) or res.time_s > guess.t[-1] * (1 + 1e-3):  # lost its start: try IPOPT's own
            found.append(minimum_time(move, bounds, guess, nodes, warm=False))
    usable_found = [r for r in found if usable(r)]
    return min(usable_found, key=lambda r: r.time_s) if usable_found else None


def along_path(path, limits, guess: Guess, nodes: int = 400) -> OcpResult:
    """The minimum time along a fixed path (a BSpline) under the same limits: a jerk-limited time-optimal
    parameterisation, which tells the profiler's timing apart from the path's shape. `guess` gives
    the start: setpoints along this path, whose arc length is taken from their points."""
    import casadi as ca

    length = path.length
    grid = np.linspace(0.0, length, 4000)
    curvature = ca.interpolant("kappa", "linear", [grid], path.curvature(path.parameter_at(grid)))
    opti = ca.Opti()
    total = opti.variable()
    s, v, a, j = (opti.variable(nodes) for _ in range(4))
    h = total / (nodes - 1)
    for state, rate in ((s, v), (v, a), (a, j)):
        opti.subject_to(state[1:] == state[:-1] + h / 2 * (rate[1:] + rate[:-1]))
    kappa = ca.vertcat(*[curvature(s[i]) for i in range(nodes)])
    opti.subject_to(opti.bounded(0, s, length))
    _tangential_limits(opti, limits, v, a, j)
    opti.subject_to(v ** 2 * kappa <= _normal_acc_limit(limits))
    opti.subject_to(v ** 3 * kappa ** 2 <= limits.j_max)
    for row, at in ((0, 0.0), (nodes - 1, length)):
        opti.subject_to(s[row] == at)
    opti.minimize(total)
    tk = np.linspace(0.0, guess.t[-1], nodes)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(guess.xyz, axis=0), axis=1))])
    opti.set_initial(total, guess.t[-1])
    for var, values in ((s, arc * length / arc[-1]), (v, guess.v), (a, guess.a), (j, guess.j)):
        opti.set_initial(var, np.interp(tk, guess.t, values))

    def points(sol):
        return np.asarray(path.evaluate(path.parameter_at(np.clip(np.asarray(sol.value(s)), 0.0, length))))

    return _solve(opti, total, points, v, warm=True, max_iter=3000)
