"""`make bench`: the hot-path figures beside their references, medians over repeats.

    .venv/bin/python benchmarks/run.py [--quick]
"""
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from cobotplan.arm.follow import follow
from cobotplan.baselines.manual import manual_trajectory
from cobotplan.model.cell import build_cell, load_cell
from cobotplan.profile.limits import Limits
from cobotplan.optimize.abc import ABCSettings, abc_minimize
from cobotplan.optimize.termination import Termination
from cobotplan.planning.problem import MoveProblem
from cobotplan.path.bspline import BSpline
from cobotplan.profile import _scurve
from cobotplan.profile.profiler import PathGrid, profile_path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from support import topp_paths, topp_time  # noqa: E402 - the tests' independent TOPP reference
import profile_optimality  # noqa: E402 - beside this script
import mesh_rate  # noqa: E402 - beside this script

LIM = Limits()
CTRL = np.array([[0, 0, 0.2], [0.15, 0.05, 0.25], [0.3, 0.2, 0.3], [0.35, 0.4, 0.3], [0.5, 0.5, 0.25],
                 [0.65, 0.45, 0.2], [0.8, 0.5, 0.2], [0.9, 0.6, 0.2]])


def median_time(fn, repeats=7, number=200):
    fn()
    samples = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(number):
            fn()
        samples.append((time.perf_counter() - t) / number)
    return statistics.median(samples)


def toppra_time(path: BSpline):
    import toppra as ta
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    ta.setup_logging("WARNING")
    s = np.linspace(0, 1, 201)
    tp = ta.SplineInterpolator(s, path.evaluate(s))
    vc = constraint.JointVelocityConstraint(np.array([LIM.v_max] * 3))
    ac = constraint.JointAccelerationConstraint(np.array([LIM.a_max] * 3))

    instance = algo.TOPPRA([vc, ac], tp, parametrizer="ParametrizeConstAccel")

    def run():  # the parameterization only: no trajectory object is built
        instance.compute_parameterization(0, 0)

    return median_time(run, repeats=5, number=5)


def evaluation_rates(problem: MoveProblem, iters: int, repeats: int) -> list[float]:
    """Objective evaluations per second of whole ABC searches (seeds: the straight line and the manual route)."""
    rates = []
    for r in range(repeats):
        t = time.perf_counter()
        res = abc_minimize(problem, ABCSettings(), Termination(iters), np.random.default_rng(r),
                           (problem.straight_seed(), problem.route_seed(problem.move.route)))
        rates.append(res.nfev / (time.perf_counter() - t))
    return rates


def arm_sweep_line(arm, traj, shapes, pace_m_s: float) -> str:
    """The arm repair's constraint per candidate (IK at ARM_SAMPLES points, the links' hull surface
    points against the shapes), beside coal's exact clearance of the links at the same poses."""
    from cobotplan.arm.clearance import link_clearance
    from cobotplan.arm.sweep import ArmSweep
    from cobotplan.planning.arm.repair import ARM_SAMPLES

    points = traj.xyz[np.linspace(0, len(traj.xyz) - 1, ARM_SAMPLES).astype(int)]
    sweep = ArmSweep(arm, shapes, pace_m_s)
    joints, _ = sweep.joints(points)
    sweep.sweep(points)   # compiled before timing
    proxy, exact = [], []
    for _ in range(7):
        t = time.perf_counter()
        sweep.sweep(points)
        proxy.append(time.perf_counter() - t)
        t = time.perf_counter()
        link_clearance(arm, joints, shapes)
        exact.append(time.perf_counter() - t)
    return (f"  arm links' sweep per candidate (the arm repair's constraint): {statistics.median(proxy) * 1e3:6.2f} ms "
            f"| coal's exact link clearance at the same {ARM_SAMPLES} poses, without IK: "
            f"{statistics.median(exact) * 1e3:6.2f} ms")


def main(quick: bool):
    path = BSpline(CTRL)
    grid = PathGrid.for_path(path)
    la = LIM.as_array()
    t_profile = median_time(lambda: grid.time(path.ctrl, la))
    rng = np.random.default_rng(0)
    cases = [(v0, v1, L) for v0, v1, L in zip(rng.uniform(0, 0.1, 1000), rng.uniform(0, 0.1, 1000),
                                                 rng.uniform(0.1, 1.0, 1000))]

    def segments():
        for v0, v1, L in cases:
            _scurve.plan_segment(v0, v1, L, 0.1, 0.1, 0.15)

    t_seg = median_time(segments, repeats=5, number=3) / len(cases)
    try:
        t_toppra = toppra_time(path)
    except Exception as exc:  # noqa: BLE001 - a missing reference is reported, not fatal
        t_toppra = float("nan")
        print(f"toppra unavailable: {exc}")
    cell = load_cell("configs/paper_cell.yaml")
    move = next(m for m in cell.moves if m.name == "A2-3")
    problem = MoveProblem(move, 8, 4, cell.bounds, 50)
    iters = 2000 if quick else cell.config.optimizer.iterations  # a whole Table 1 search, as the optimiser runs it
    abc_minimize(problem, ABCSettings(), Termination(20), np.random.default_rng(1), (problem.straight_seed(),))
    rates = evaluation_rates(problem, iters, 1 if quick else 3)
    print("cobotplan benchmarks (medians; 2-core machine, noisy)")
    print(f"  full-path profile, 8-point cubic:   {t_profile * 1e6:9.1f} us   | toppra on the same path: "
          f"{t_toppra * 1e6:9.1f} us   -> {t_toppra / t_profile:6.1f}x faster (target >= 10x)")
    print("    (not the same problem: cobotplan plans the jerk-limited S-curve duration under tangential v, a, j,\n"
          "     centripetal a, j and chord limits on its own grid; toppra solves TOPP-RA's parameterization on\n"
          "     201 gridpoints under per-axis |v| <= v_max and |a| <= a_max boxes, with no jerk limit)")
    print(f"  S-curve segments per second:        {1 / t_seg:12,.0f}")
    print("  profile time / TOPP (acceleration-limited, exact v^2 passes) on the issue's test paths:")
    for j_max in (0.15, 1.0, 10.0, 100.0, 1000.0):
        lim = LIM.replace(j_max=j_max)
        cells = []
        for p in topp_paths(np.random.default_rng(20240816)):
            prof = profile_path(p, lim)
            cells.append(f"{prof.duration / topp_time(p, lim):.5f} ({prof.segmentation.name.lower()})")
        print(f"    j_max = {j_max:7g} m/s^3: " + "   ".join(cells) + ("   (target <= 1.005)" if j_max == 1000 else ""))
    profile_optimality.report(5 if quick else 30, 1)
    print(f"  objective evaluations per second:   {statistics.median(rates):12,.0f} (one core, ABC on A2-3 over "
          f"{iters} cycles; target >= 50,000)")
    mesh_rate.report(evaluation_rates, iters, 1 if quick else 3)
    if cell.arm is not None:
        bare = build_cell(cell.config.model_copy(update={"robot": cell.config.robot.model_copy(update={"arm": None})}))
        bare_move = next(m for m in bare.moves if m.name == "A2-3")
        bare_rates = evaluation_rates(MoveProblem(bare_move, 8, 4, bare.bounds, 50), iters, 1 if quick else 3)
        print(f"    the same cell without its arm:    {statistics.median(bare_rates):12,.0f} (the arm adds "
              f"{len(move.keepouts.shapes) - len(bare_move.keepouts.shapes)} shapes: reach, axis, tool envelopes)")
        manual = manual_trajectory(move.route, move.limits)
        follow(cell.arm, manual.t[:50], manual.xyz[:50], move.keepouts.shapes, move.limits.v_max)   # compiled before timing
        walls = []
        for _ in range(3):
            t = time.perf_counter()
            motion = follow(cell.arm, manual.t, manual.xyz, move.keepouts.shapes, move.limits.v_max)
            walls.append(time.perf_counter() - t)
        print(f"  arm: IK and every joint check at every setpoint: {statistics.median(walls) / len(manual.t) * 1e6:6.2f} "
              f"us per setpoint ({len(manual.t):,} setpoints of A2-3's manual route, "
              f"{'passed' if motion.report.ok else 'failed'})")
        print(arm_sweep_line(cell.arm, manual, move.keepouts.shapes, move.limits.v_max))
        print(torque_line(cell, motion.joints, manual.t, walls, len(manual.t)))
    if not quick:
        walls = []
        with tempfile.TemporaryDirectory() as kept:
            for r in range(3):
                with tempfile.TemporaryDirectory() as out:  # a fresh directory: nothing cached
                    t = time.perf_counter()
                    done = subprocess.run([sys.executable, "-m", "cobotplan", "optimize", "configs/paper_cell.yaml",
                                           "-o", out, "--jobs", "2", "--no-figures", "--json"], check=False,
                                          stdout=subprocess.DEVNULL)
                    walls.append(time.perf_counter() - t)
                    if done.returncode != 0:
                        print(f"  (optimize exited {done.returncode})")
                    if r == 0:
                        shutil.copytree(out, Path(kept) / "run")
            print(f"  whole 12-move cycle, Table 1 budget: {statistics.median(walls):8.1f} s wall (2 jobs, median of 3) | "
                  f"the paper: 24.75 h; target <= 60 s")
            print(simulation_line(Path(kept) / "run"))


def torque_line(cell, joints: np.ndarray, t: np.ndarray, check_walls: list, n: int) -> str:
    """The torque check's cost per setpoint (pinocchio's RNEA with a 1 kg item), beside the whole joint check's."""
    from cobotplan.arm.dynamics import setpoint_torques

    item = cell.items["solid-1kg"]
    dt = float(t[1] - t[0])
    setpoint_torques(cell.arm, item, joints[:50], dt)
    walls = []
    for _ in range(5):
        start = time.perf_counter()
        setpoint_torques(cell.arm, item, joints, dt)
        walls.append(time.perf_counter() - start)
    return (f"  arm: the torque check (RNEA, 1 kg item) per setpoint:  {statistics.median(walls) / n * 1e6:6.2f} us "
            f"| of the whole joint check's {statistics.median(check_walls) / n * 1e6:6.2f} us")


def simulation_line(results: Path) -> str:
    """`cobotplan simulate` on the paper cycle's results, every move carrying the 1 kg item (MuJoCo, 1 kHz servo)."""
    try:
        import mujoco  # noqa: F401
    except ImportError:
        return "  simulation: mujoco not installed (pip install 'cobotplan[sim]')"
    walls, code = [], 0
    for _ in range(3):
        start = time.perf_counter()
        code = subprocess.run([sys.executable, "-m", "cobotplan", "simulate", str(results), "--item", "solid-1kg",
                               "--jobs", "2", "--json", "-o", str(results / "sim")], check=False,
                              stdout=subprocess.DEVNULL).returncode
        walls.append(time.perf_counter() - start)
    simulated = sum(1 for _ in (results / "sim").glob("*-*.csv"))
    return (f"  simulation of the whole cycle carrying 1 kg: {statistics.median(walls):8.1f} s wall (2 jobs, median of 3, "
            f"{simulated} moves, exit {code}) | target <= 30 s")


if __name__ == "__main__":
    main("--quick" in sys.argv)
