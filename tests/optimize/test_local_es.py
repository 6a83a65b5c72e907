"""The local evolution strategy on the toy constrained problem: it repairs an infeasible start, then
refines to the known optimum, within its budget and bounds, reproducibly."""
import numpy as np
import pytest

from cobotplan.optimize.local_es import local_es
from cobotplan.optimize.result import Status
from support import Toy


def test_an_infeasible_start_is_repaired_and_refined_to_the_optimum():
    toy = Toy()
    start = np.array([0.1, 0.1, 0.9, 0.9])  # x0 + x1 = 0.2 < 1: infeasible
    res = local_es(toy, start, 6000, np.random.default_rng(0))
    assert res.status is Status.FEASIBLE and res.violation == 0
    assert res.fun == pytest.approx(0.08, abs=2e-3)
    assert res.x[0] + res.x[1] >= 1.0 and np.all((res.x >= 0) & (res.x <= 1))
    assert res.nfev == toy.nfev <= 6000


def test_never_worse_than_its_start_and_reproducible():
    start = np.array([0.5, 0.5, 0.5, 0.5])  # feasible, f = 0.16
    a = local_es(Toy(), start, 800, np.random.default_rng(7))
    b = local_es(Toy(), start, 800, np.random.default_rng(7))
    assert a.fun <= 0.16 and np.array_equal(a.x, b.x) and a.fun == b.fun


def test_a_budget_below_one_generation_returns_the_start():
    start = np.array([0.1, 0.1, 0.9, 0.9])
    res = local_es(Toy(), start, 5, np.random.default_rng(0))
    assert res.status is Status.INFEASIBLE and np.array_equal(res.x, start) and res.nfev == 1
