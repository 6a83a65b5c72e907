"""What a move's turns cost, whatever the profiler: the acceleration-limited time-optimal time (no jerk
limit, the tests' independent TOPP) along the reported path, and along a straight line of the same
length. Their ratio is what this path's turns cost under the acceleration limits alone, which the
route estimate (a straight move of the shortest route's length) cannot see.

    python benchmarks/turn_cost.py results/zoo/u_detour U1-2 configs/zoo/u_detour.yaml
(after `make zoo`; the first argument is the results directory whose control_points/ holds the move).
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from support import topp_time  # noqa: E402 - the tests' independent TOPP reference


def main(results: Path, move_name: str, cell_file: Path) -> None:
    from cobotplan.model.cell import load_cell
    from cobotplan.output.report import reported_path
    from cobotplan.path.bspline import BSpline

    cell = load_cell(cell_file)
    move = next(m for m in cell.moves if m.name == move_name)
    path = reported_path(results, move_name, cell.config.spline.order)
    line = BSpline(np.linspace([0.0, 0.0, 0.0], [path.length, 0.0, 0.0], 8))
    on_path, on_line = topp_time(path, move.limits), topp_time(line, move.limits)
    print(f"{move_name}: path {path.length:.4f} m; acceleration-limited time-optimal (no jerk limit): "
          f"{on_path:.3f} s along the path, {on_line:.3f} s along a straight line as long "
          f"(+{100 * (on_path / on_line - 1):.2f} % from the turns alone)")


if __name__ == "__main__":
    main(Path(sys.argv[1]), sys.argv[2], Path(sys.argv[3]))
