"""Does a bigger search pay on the hardest moves? Each named move planned twice, side by side: at the
cell's own budget, and with RESTARTS independent colonies that each run every cycle (no stall rule).
If the bigger search finds little more, what is left of the move's gap to its route estimate is
not the search's: with most of it in bends, it is what the turns cost.

    python benchmarks/budget.py [CELL MOVE ...]      (default: configs/zoo/u_detour.yaml U1-2 U2-3)
e.g. python benchmarks/budget.py results/random/random5.yaml R1-2   (after `make random-cells`)

The two plans of a move run at once, one core each; the bigger one takes about RESTARTS times longer.
"""
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

from cobotplan.output.layout import ResultsLayout

RESTARTS = 3
BIGGER = {"restarts": RESTARTS, "stall_iterations": None}
DEFAULT_MOVES = [(Path("configs/zoo/u_detour.yaml"), "U1-2"), (Path("configs/zoo/u_detour.yaml"), "U2-3")]


def _plans(cell_file: Path, move: str, work: Path) -> list[dict]:
    """The move's summary at the cell's budget and at the bigger one."""
    config = yaml.safe_load(cell_file.read_text())
    bigger = dict(config, optimizer={**config.get("optimizer", {}), **BIGGER})
    runs = []
    for label, cell in (("own", config), ("bigger", bigger)):
        path = work / f"{cell_file.stem}-{move}-{label}.yaml"
        path.write_text(yaml.safe_dump(cell, sort_keys=False))
        out = work / path.stem
        args = [sys.executable, "-m", "cobotplan", "optimize", str(path), "-o", str(out), "--moves", move,
                "--jobs", "1", "--no-figures", "--no-timing"]
        runs.append((out, subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)))
    plans = []
    for out, proc in runs:
        _, err = proc.communicate()
        if proc.returncode not in (0, 1):
            sys.exit(f"optimize {cell_file} --moves {move} failed ({proc.returncode}): {err[-800:]}")
        plans.append(json.loads(ResultsLayout(out).summary.read_text())["moves"][move])
    return plans


def main(pairs: list[tuple[Path, str]]) -> None:
    print(f"each move at its cell's budget and with {RESTARTS} restarts, every cycle run (seed: the cell's)")
    print(f"  {'move':22} {'budget':7} {'time [s]':>9} {'gap est.':>9} {'its bends':>10} {'evaluations':>12} "
          f"{'control pts':>12} {'outcome':>10}")
    with tempfile.TemporaryDirectory() as tmp:
        for cell_file, move in pairs:
            for label, plan in zip(("own", "bigger"), _plans(cell_file, move, Path(tmp))):
                print(f"  {cell_file.stem + ' ' + move:22} {label:7} {plan['time_s']:9.3f} "
                      f"{plan['gap_to_estimate_pct']:8.2f}% {plan['bend_cost_pct']:9.2f}% {plan['evaluations']:12,d} "
                      f"{plan['control_points']:12d} {plan['outcome']:>10}")


if __name__ == "__main__":
    argv = sys.argv[1:]
    if len(argv) % 2:
        sys.exit("usage: python benchmarks/budget.py [CELL MOVE ...]")
    main([(Path(c), m) for c, m in zip(argv[::2], argv[1::2])] or DEFAULT_MOVES)
