"""A local (1+lambda) evolution strategy with Deb's rules: repair a point, then refine it.

Each generation mutates a random share of the coordinates of the current point (Gaussian, one step
size for all); the Deb-best offspring replaces it if Deb-better, and the step grows on a success and
shrinks otherwise. Unlike Nelder-Mead it needs no feasible start (an infeasible point is first pulled
to feasibility by the violation) and it scales to the 60+ coordinates of a finely split spline, where
a simplex stalls. The Generator is the caller's, so a run is reproducible.
"""
from dataclasses import dataclass

import numpy as np

from cobotplan.optimize.problem import Problem
from cobotplan.optimize.result import OptimizeResult, Status, deb_best_index, deb_better


@dataclass(frozen=True)
class LocalESSettings:
    offspring: int = 16           # per generation (one batch evaluation)
    mutation_share: float = 0.2   # expected share of the coordinates each offspring changes
    initial_step: float = 0.002   # the Gaussian's standard deviation at the start [m]
    min_step: float = 1e-5        # [m]
    max_step: float = 0.02        # [m]
    grow: float = 1.5             # step factor after a better offspring ...
    shrink: float = 0.93          # ... and after none (success rate 1/6 balances them)


def local_es(problem: Problem, x0: np.ndarray, max_evaluations: int, rng: np.random.Generator,
             settings: LocalESSettings = LocalESSettings()) -> OptimizeResult:
    """Minimise from x0 within max_evaluations (Deb's rules: feasible first, then the objective)."""
    lo, hi = problem.lower, problem.upper
    x = np.clip(np.asarray(x0, dtype=float), lo, hi)
    e = problem.evaluate(x[None, :])
    f, v = float(e.times[0]), float(e.violations[0])
    nfev, nit, step = 1, 0, settings.initial_step
    history = [(nfev, f if v == 0 else np.inf)]
    while nfev + settings.offspring <= max_evaluations:
        nit += 1
        mask = rng.random((settings.offspring, x.size)) < settings.mutation_share
        X = np.clip(x + step * rng.standard_normal((settings.offspring, x.size)) * mask, lo, hi)
        e = problem.evaluate(X)
        nfev += settings.offspring
        k = deb_best_index(e.times, e.violations)
        if deb_better(e.times[k], e.violations[k], f, v):
            x, f, v = X[k], float(e.times[k]), float(e.violations[k])
            step = min(step * settings.grow, settings.max_step)
            history.append((nfev, f if v == 0 else np.inf))
        else:
            step = max(step * settings.shrink, settings.min_step)
    status = Status.FEASIBLE if v == 0 else Status.INFEASIBLE
    message = f"{'feasible' if v == 0 else 'still infeasible'} after {nit} generations, step {step:.3g} m"
    return OptimizeResult(x, f, v, nfev, nit, status, message, history)
