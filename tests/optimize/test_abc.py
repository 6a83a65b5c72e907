"""The ABC optimiser, its termination and Nelder-Mead on a toy constrained problem with a known optimum."""
import numpy as np
import pytest

from cobotplan.optimize.abc import ABCSettings, abc_minimize
from cobotplan.optimize.neldermead import refine
from cobotplan.optimize.problem import Audit
from cobotplan.optimize.result import Status, deb_better
from cobotplan.optimize.termination import Termination
from support import Ev, Toy


def test_finds_the_constrained_optimum():
    res = abc_minimize(Toy(), ABCSettings(food_sources=10), Termination(400), np.random.default_rng(3))
    assert res.feasible and res.violation == 0
    assert res.fun == pytest.approx(0.08, abs=2e-3)
    nm = refine(Toy(), res.x, 2000)
    assert nm.feasible and nm.fun <= res.fun and nm.fun == pytest.approx(0.08, abs=1e-5)


def test_result_object_counts():
    p = Toy()
    res = abc_minimize(p, ABCSettings(food_sources=10), Termination(50), np.random.default_rng(0))
    assert res.nit == 50 and res.nfev == p.nfev
    assert res.population.shape == (10, 4) and res.status is Status.FEASIBLE and "50" in res.message


def test_same_generator_seed_same_result_and_own_generator():
    a = abc_minimize(Toy(), ABCSettings(food_sources=8), Termination(100), np.random.default_rng(5))
    np.random.seed(0)  # the global RNG must not matter
    b = abc_minimize(Toy(), ABCSettings(food_sources=8), Termination(100), np.random.default_rng(5))
    assert np.array_equal(a.x, b.x) and a.fun == b.fun
    c = abc_minimize(Toy(), ABCSettings(food_sources=8), Termination(100), np.random.default_rng(6))
    assert not np.array_equal(a.x, c.x)


def test_never_worse_than_a_feasible_seed():
    seed = np.array([0.5, 0.5, 0.3, 0.31])  # f = 0.0801
    f_seed = Toy().evaluate(seed).times[0]
    for s in range(10):
        res = abc_minimize(Toy(), ABCSettings(food_sources=6), Termination(1), np.random.default_rng(s), (seed,))
        assert res.feasible and res.fun <= f_seed


def test_infeasible_when_nothing_is_feasible():
    class Impossible(Toy):
        def evaluate(self, X):
            X = np.atleast_2d(X)
            return Ev(np.full(X.shape[0], np.inf), 3.0 - X[:, 0] - X[:, 1])  # x0 + x1 >= 3: never

    res = abc_minimize(Impossible(), ABCSettings(food_sources=6), Termination(30), np.random.default_rng(1))
    assert not res.feasible and res.status is Status.INFEASIBLE and res.violation == pytest.approx(1.0, abs=0.05)
    assert refine(Impossible(), res.x, 100).status is Status.INFEASIBLE  # the barrier: no refinement from there


def test_stops_at_a_proven_lower_bound():
    seed = np.array([0.5, 0.5, 0.3, 0.3])  # exactly the optimum
    res = abc_minimize(Toy(), ABCSettings(food_sources=6), Termination(10_000, target=0.08 + 1e-12),
                       np.random.default_rng(0), (seed,))
    assert res.status is Status.LOWER_BOUND and res.nit == 0 and res.feasible


@pytest.mark.parametrize("a, b, expected", [
    ((1.0, 0.0), (2.0, 0.0), True),       # both feasible: lower objective
    ((5.0, 0.0), (1.0, 0.1), True),       # feasible beats infeasible
    ((np.inf, 0.2), (np.inf, 0.1), False),  # both infeasible: less violation
    ((np.inf, 0.1), (np.inf, 0.2), True),
    ((1.0, 0.0), (1.0, 0.0), False),      # ties keep the incumbent
])
def test_deb_rules(a, b, expected):
    assert deb_better(*a, *b) is expected


def test_an_audit_that_fails_stops_the_search_with_the_last_best_that_passed():
    # the audit rejects points within 0.01 of the optimum: the evaluation's "blind spot"
    audit = Audit(lambda x: Toy().evaluate(x).times[0] >= 0.09, every=5)
    res = abc_minimize(Toy(), ABCSettings(food_sources=10), Termination(400), np.random.default_rng(3), audit=audit)
    assert res.status is Status.AUDIT_FAILED and res.nit < 400 and res.feasible
    assert audit.passes(res.x) and res.fun == Toy().evaluate(res.x).times[0]
    assert "kept the last that passed" in res.message


def test_an_audit_that_always_passes_changes_nothing():
    plain = abc_minimize(Toy(), ABCSettings(food_sources=8), Termination(200), np.random.default_rng(5))
    audited = abc_minimize(Toy(), ABCSettings(food_sources=8), Termination(200), np.random.default_rng(5),
                           audit=Audit(lambda x: True, every=7))
    assert np.array_equal(plain.x, audited.x) and plain.nit == audited.nit and audited.status is plain.status


def test_a_search_whose_best_never_passed_the_audit_runs_on():
    res = abc_minimize(Toy(), ABCSettings(food_sources=8), Termination(100), np.random.default_rng(5),
                       audit=Audit(lambda x: False, every=5))
    assert res.nit == 100 and res.status is Status.FEASIBLE  # nothing that passed to return: no stop
