"""Is a reported move at a local optimum? Local searches (the polish's evolution strategy, on the polish's
dense, padded problem) restarted from its path: with the polish's steps, with larger ones, and with the
path's height swing scaled (a helix bends less than a flat turn). Each restart is verified at every
setpoint; the fastest is printed beside the reported time.

    python benchmarks/local_restarts.py results/zoo/u_detour U1-2 configs/zoo/u_detour.yaml [EVALUATIONS]
(after `make zoo`; the first argument is the results directory whose control_points/ holds the move).
"""
import sys
from pathlib import Path

import numpy as np

STEPS = ((5e-4, 2e-3), (2e-3, 2e-2), (5e-3, 5e-2))   # (initial, max) step [m]
HEIGHT_SCALES = (2.0, 4.0, 8.0)


def main(results: Path, move_name: str, cell_file: Path, evaluations: int) -> None:
    from cobotplan.batch.tasks import plan_settings
    from cobotplan.model.cell import load_cell
    from cobotplan.optimize.local_es import LocalESSettings, local_es
    from cobotplan.output.report import reported_path
    from cobotplan.planning.problem import MoveProblem
    from cobotplan.planning.stages import LOCAL_CHECK_PAD_M, timed

    cell = load_cell(cell_file)
    move = next(m for m in cell.moves if m.name == move_name)
    settings = plan_settings(cell)
    path = reported_path(results, move_name, settings.order)
    ctrl = path.ctrl
    base = MoveProblem(move, ctrl.shape[0], settings.order, np.asarray(cell.bounds, dtype=float), settings.check_points,
                       knots=path.knots)
    dense = base.padded(settings.dense_check_points, LOCAL_CHECK_PAD_M)
    reported = timed(base, ctrl[1:-1].ravel()).trajectory.duration
    print(f"{move_name}: reported {reported:.3f} s ({ctrl.shape[0]} control points); restarts of "
          f"{evaluations} evaluations each, verified at every setpoint:")
    rng = np.random.default_rng(1)
    z0 = 0.5 * (move.start[2] + move.end[2])
    starts = [(f"steps {a:g} to {b:g} m", ctrl, LocalESSettings(initial_step=a, max_step=b)) for a, b in STEPS]
    for k in HEIGHT_SCALES:
        swung = ctrl.copy()
        swung[1:-1, 2] = z0 + k * (ctrl[1:-1, 2] - z0)
        starts.append((f"height swing x{k:g}", swung, LocalESSettings(initial_step=2e-3, max_step=2e-2)))
    best = np.inf
    for label, start, es in starts:
        x = np.clip(start[1:-1].ravel(), dense.lower, dense.upper)
        run = local_es(dense, x, evaluations, rng, es)
        found = timed(base, run.x)
        ok = run.violation == 0 and found.report.ok
        best = min(best, found.trajectory.duration) if ok else best
        print(f"  {label:22} {found.trajectory.duration:.3f} s ({'verified' if ok else 'not verified'})")
    print(f"  fastest restart {best:.3f} s against the reported {reported:.3f} s")


if __name__ == "__main__":
    main(Path(sys.argv[1]), sys.argv[2], Path(sys.argv[3]), int(sys.argv[4]) if len(sys.argv) > 4 else 60000)
