"""The profiler and the search against an independent optimum: the minimum-time optimal control of the same
limit model (tests/ocp_reference.py, CasADi and IPOPT), which uses none of our spline, search or profiler."""
import numpy as np
import pytest
from ocp_reference import Guess, along_path, best_of, minimum_time
from support import topp_paths, topp_time

from cobotplan.config.cell_schema import BoundsConfig
from cobotplan.geometry.shapes import KeepOuts
from cobotplan.model.cell import Move, load_cell
from cobotplan.path.bspline import BSpline
from cobotplan.profile.limits import Limits
from cobotplan.profile.profiler import profile_path
from cobotplan.profile.setpoints import interpolate

pytestmark = pytest.mark.slow  # IPOPT solves: in make test, not in make test-fast

FREE = BoundsConfig(x=(-2.0, 2.0), y=(-2.0, 2.0), z=(-2.0, 2.0))
# the collocation's discretisation error, relative (measured: at most 1e-5 above the profiler here)
TIME_TOLERANCE = 1e-4


def free_move(start, end, limits) -> Move:
    return Move(name="M1-2", sequence="M", start=np.asarray(start, float), end=np.asarray(end, float),
                waypoints=np.zeros((0, 3)), limits=limits, keepouts=KeepOuts(()), safety_area=None)


def guess_of(path: BSpline, limits: Limits, stretch: float = 1.0) -> Guess:
    """The profiler's trajectory along `path`, slowed `stretch` times, as a start for the solver."""
    traj = interpolate(path, profile_path(path, limits))
    return Guess(traj.t * stretch, traj.xyz, traj.v / stretch, traj.a / stretch ** 2, traj.j / stretch ** 3)


@pytest.mark.parametrize("limits, end", [
    (Limits(), [0.76, -0.2, 0.3]),                                           # the paper's, jerk-bound
    (Limits(v_max=0.2, a_max=0.2, j_max=0.5), [0.5, 0.3, 0.45]),              # reaches v_max
    (Limits(v_max=0.5, a_max=1.0, j_max=5.0), [0.18, -0.17, 0.31]),          # too short to reach it
])
def test_the_profilers_straight_move_is_time_optimal(limits, end):
    """Started from a bowed path, slowed by 30 %, the solver straightens it and lands on the profiler's
    time for the straight line: no motion under these limits is faster, and the S-curve gives nothing away."""
    start = np.array([0.1, -0.2, 0.3])
    line = BSpline(np.linspace(start, end, 8))
    bow = np.linspace(start, end, 8) + np.outer(np.sin(np.linspace(0, np.pi, 8)), [0.0, 0.0, 0.05])
    best = minimum_time(free_move(start, end, limits), FREE, guess_of(BSpline(bow), limits, stretch=1.3))
    profiled = interpolate(line, profile_path(line, limits)).duration
    assert best.converged, best.status
    # the profiler rounds its duration up to whole periods
    assert profiled - limits.dt - TIME_TOLERANCE * profiled <= best.time_s <= profiled * (1 + TIME_TOLERANCE)
    assert best.length_m == pytest.approx(np.linalg.norm(np.subtract(end, start)), rel=1e-3)


def test_the_solver_keeps_the_nodes_clear_and_cannot_beat_the_straight_line():
    """A box across the line: the solver's route goes round it, clear at every node, and takes longer
    than the straight line it cannot use."""
    cell = load_cell("configs/zoo/narrow_slot.yaml")
    move = cell.moves[0]
    around = np.vstack([move.start, *move.waypoints, move.end])
    best = best_of(move, cell.config.bounds, [guess_of(BSpline.through(around), move.limits)])
    line = BSpline(np.linspace(move.start, move.end, 8))
    assert best is not None
    assert move.keepouts.clearance(best.xyz).min() >= -2e-5
    assert move.keepouts.clearance(np.linspace(move.start, move.end, 200)).min() < 0  # the line is blocked
    assert best.time_s > interpolate(line, profile_path(line, move.limits)).duration * (1 + 0.05)


@pytest.mark.parametrize("limits", [Limits(), Limits(v_max=0.2, a_max=0.2, j_max=0.5),
                                    Limits(v_max=1.0, a_max=2.0, j_max=10.0)])
def test_the_profile_is_never_faster_than_the_time_optimal_motion_along_its_path(rng, limits):
    """On a fixed and a random curved path, the profiler's time lies between the jerk-limited time optimum
    along the same path (faster would break a limit somewhere) and, below that, the acceleration-only
    optimum, which knows no jerk limit."""
    for path in topp_paths(rng):
        traj = interpolate(path, profile_path(path, limits))
        optimum = along_path(path, limits, Guess(traj.t, traj.xyz, traj.v, traj.a, traj.j))
        assert optimum.converged, optimum.status
        assert topp_time(path, limits) * (1 - TIME_TOLERANCE) <= optimum.time_s
        assert optimum.time_s <= traj.duration * (1 + TIME_TOLERANCE)
