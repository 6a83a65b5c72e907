"""Objective evaluations per second on a small cell, without and with the arm (its reach shell adds two shapes).

Run: .venv/bin/python benchmarks/arm_rate.py
"""
import copy
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from arm.common import ARM_MINI  # noqa: E402 - the tests' small arm cell
from cobotplan.config.cell_schema import CellConfig
from cobotplan.model.cell import build_cell
from cobotplan.planning.problem import MoveProblem
from cobotplan.optimize.abc import ABCSettings, abc_minimize
from cobotplan.optimize.termination import Termination
for with_arm in (False, True):
    c = copy.deepcopy(ARM_MINI)
    if not with_arm: del c["robot"]["arm"]
    cell = build_cell(CellConfig(**c))
    move = cell.moves[0]
    problem = MoveProblem(move, 8, 4, cell.bounds, 50)
    abc_minimize(problem, ABCSettings(), Termination(20), np.random.default_rng(1), (problem.straight_seed(),))
    rates = []
    for r in range(3):
        t = time.perf_counter()
        res = abc_minimize(problem, ABCSettings(), Termination(2000), np.random.default_rng(r), (problem.straight_seed(),))
        rates.append(res.nfev / (time.perf_counter() - t))
    print("arm" if with_arm else "no arm", len(move.keepouts.shapes), "shapes", f"{statistics.median(rates):,.0f} evals/s")
