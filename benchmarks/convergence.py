"""Convergence: does 10x Table 1's budget improve any move by more than 1 %?

Runs `cobotplan optimize` on the paper cell at the config's budget and at 10x
(the first is `make run`'s results/paper_cell; both are cached, so a rerun only reports), then
prints each move's time side by side.
"""
import json
import subprocess
import sys
from pathlib import Path

CELL = "configs/paper_cell.yaml"


def run(iterations: int | None, out: Path) -> dict:
    args = [sys.executable, "-m", "cobotplan", "optimize", CELL, "-o", str(out), "--no-figures", "--json"]
    if iterations:
        args += ["--iterations", str(iterations)]
    res = subprocess.run(args, capture_output=True, text=True)
    if res.returncode != 0:
        sys.exit(f"optimize failed ({res.returncode}): {res.stderr[-500:]}")
    return json.loads(res.stdout)


def main() -> None:
    base = run(None, Path("results/paper_cell"))  # what `make run` wrote (cached: reused)
    budget = base["settings"]["iterations"]
    long = run(10 * budget, Path("results/convergence/x10"))
    print(f"convergence on {CELL}: {budget} vs {10 * budget} ABC cycles (seed {base['settings']['seed']})")
    print(f"  {'move':6} {'table 1 [s]':>12} {'10x [s]':>10} {'improvement':>12}")
    worst = 0.0
    for name, m in base["moves"].items():
        t1, t10 = m["time_s"], long["moves"][name]["time_s"]
        gain = 100.0 * (t1 - t10) / t1
        worst = max(worst, gain)
        print(f"  {name:6} {t1:12.3f} {t10:10.3f} {gain:11.2f} %")
    print(f"  cycle  {base['cycle_time_s']:12.3f} {long['cycle_time_s']:10.3f}")
    print(f"  largest improvement of a move: {worst:.2f} % (target: at most 1 %)")


if __name__ == "__main__":
    main()
