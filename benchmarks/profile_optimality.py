"""How much time the profiler gives away against the jerk-limited time optimum along the same path
(tests/ocp_reference.py's along_path: CasADi and IPOPT, the same limit model): on the tests' fixed curved
path and on seeded random cubic B-splines of 8 control points in a 0.8 m cube, at the paper's, a medium
and a fast limit set. Random paths bend far more than an optimised one does.

    python benchmarks/profile_optimality.py [RANDOM_PATHS] [SEED]     (default 5 paths, seed 1)
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from ocp_reference import Guess, along_path  # noqa: E402 - the tests' independent reference
from support import topp_paths  # noqa: E402

LIMIT_SETS = {"paper (0.1, 0.1, 0.15)": dict(v_max=0.1, a_max=0.1, j_max=0.15),
              "medium (0.2, 0.2, 0.5)": dict(v_max=0.2, a_max=0.2, j_max=0.5),
              "fast (1, 2, 10)": dict(v_max=1.0, a_max=2.0, j_max=10.0)}


def main(random_paths: int, seed: int) -> None:
    from cobotplan.path.bspline import BSpline
    from cobotplan.profile.limits import Limits
    from cobotplan.profile.profiler import profile_path
    from cobotplan.profile.setpoints import interpolate

    rng = np.random.default_rng(seed)
    paths = [topp_paths(rng)[0]] + [BSpline(rng.uniform(-0.4, 0.4, size=(8, 3))) for _ in range(random_paths)]
    print(f"profiler time over the jerk-limited time optimum along the same path (fixed path + {random_paths} "
          f"random, seed {seed})")
    for label, values in LIMIT_SETS.items():
        limits = Limits(**values)
        ratios = []
        for path in paths:
            traj = interpolate(path, profile_path(path, limits))
            best = along_path(path, limits, Guess(traj.t, traj.xyz, traj.v, traj.a, traj.j))
            ratios.append(traj.duration / best.time_s - 1 if best.converged else np.nan)
        r = 100 * np.array(ratios)
        print(f"  {label:24} fixed path {r[0]:+6.2f} %   random: median {np.nanmedian(r[1:]):+6.2f} %, "
              f"max {np.nanmax(r[1:]):+6.2f} %")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5, int(sys.argv[2]) if len(sys.argv) > 2 else 1)
