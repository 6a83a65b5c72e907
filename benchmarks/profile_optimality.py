"""How much time the profiler gives away against the jerk-limited time optimum along the same path
(tests/ocp_reference.py's along_path: CasADi and IPOPT, the same limit model), before and after the ride
plan: the compiled plans alone (the search's hot path, ProfilerSettings(ride_cells=0)) and the profile
`cobotplan profile`, the baselines and every written trajectory get. Seeded random cubic B-splines of 8
control points in a 0.8 m cube, at the paper's, a medium and a fast limit set. Random paths bend far more
than an optimised one does. The reference is started from the chosen profile's setpoints.

    python benchmarks/profile_optimality.py [RANDOM_PATHS] [SEED]     (default 30 paths, seed 1)
"""
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from ocp_reference import Guess, along_path  # noqa: E402 - the tests' independent reference

LIMIT_SETS = {"paper (0.1, 0.1, 0.15)": dict(v_max=0.1, a_max=0.1, j_max=0.15),
              "medium (0.2, 0.2, 0.5)": dict(v_max=0.2, a_max=0.2, j_max=0.5),
              "fast (1, 2, 10)": dict(v_max=1.0, a_max=2.0, j_max=10.0)}


def random_paths(count: int, seed: int) -> list:
    from cobotplan.path.bspline import BSpline

    rng = np.random.default_rng(seed)
    return [BSpline(rng.uniform(-0.4, 0.4, size=(8, 3))) for _ in range(count)]


def _timed(fn):
    t = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t


def report(count: int = 30, seed: int = 1) -> None:
    from cobotplan.profile.limits import Limits
    from cobotplan.profile.profiler import profile_path
    from cobotplan.profile.setpoints import interpolate
    from cobotplan.profile.types import ProfilerSettings

    compiled = ProfilerSettings(ride_cells=0)
    paths = random_paths(count, seed)
    profile_path(paths[0], Limits())  # compiled before timing
    print(f"  profile of a given path vs the jerk-limited optimum along it ({count} random paths, seed {seed}; "
          f"target: median <= +1.0 %, max <= +2.5 %, never below):")
    for label, values in LIMIT_SETS.items():
        limits = Limits(**values)
        before, after, t_before, t_after, kinds = [], [], [], [], {}
        for path in paths:
            old, dt_old = _timed(lambda: profile_path(path, limits, compiled))
            new, dt_new = _timed(lambda: profile_path(path, limits))
            kinds[new.segmentation.name.lower()] = kinds.get(new.segmentation.name.lower(), 0) + 1
            traj, old_traj = interpolate(path, new), interpolate(path, old)
            best = along_path(path, limits, Guess(traj.t, traj.xyz, traj.v, traj.a, traj.j))
            ok = best.converged
            before.append(100 * (old_traj.duration / best.time_s - 1) if ok else np.nan)
            after.append(100 * (traj.duration / best.time_s - 1) if ok else np.nan)
            t_before.append(dt_old)
            t_after.append(dt_new)
        b, a = np.array(before), np.array(after)
        print(f"    {label:24} before: median {np.nanmedian(b):+6.2f} %, max {np.nanmax(b):+6.2f} %, "
              f"{statistics.median(t_before) * 1e3:6.1f} ms/path | after: median {np.nanmedian(a):+6.2f} %, "
              f"max {np.nanmax(a):+6.2f} %, min {np.nanmin(a):+6.2f} %, {statistics.median(t_after) * 1e3:6.1f} ms/path "
              f"({', '.join(f'{k} {n}' for k, n in sorted(kinds.items()))}; {int(np.isnan(a).sum())} unsolved)")


if __name__ == "__main__":
    report(int(sys.argv[1]) if len(sys.argv) > 1 else 30, int(sys.argv[2]) if len(sys.argv) > 2 else 1)
