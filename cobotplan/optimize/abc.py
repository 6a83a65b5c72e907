"""Artificial Bee Colony for constrained problems (Karaboga & Akay 2011), with Deb's rules.

Synchronous variant: each phase's candidates are generated from the population
as it stood at the start of the phase, so one phase is one compiled batch
evaluation. Greedy selection then applies Deb's rules candidate by candidate.
The algorithm owns its Generator; the termination rule is a separate object.
"""
from dataclasses import dataclass
from typing import Callable

import numpy as np

from cobotplan.optimize._abc_kernels import greedy_select
from cobotplan.optimize.problem import Audit, Problem
from cobotplan.optimize.result import OptimizeResult, Status, deb_best_index, deb_better
from cobotplan.optimize.termination import Termination


@dataclass(frozen=True, kw_only=True)
class ABCSettings:
    food_sources: int = 16          # FN = NP / 2
    modification_rate: float = 0.8  # MR
    limit: int | None = None        # default FN * D
    scout_period: int | None = None  # SPP, default FN * D


def _fitness(f: np.ndarray) -> np.ndarray:
    return np.where(np.isfinite(f), 1.0 / (1.0 + np.where(np.isfinite(f), f, 0.0)), 0.0)


def abc_minimize(problem: Problem, settings: ABCSettings, termination: Termination, rng: np.random.Generator,
                 initial: tuple[np.ndarray, ...] = (), progress: Callable[[int, float, bool], None] | None = None,
                 progress_every: int = 200, audit: Audit | None = None) -> OptimizeResult:
    fn, dim = settings.food_sources, problem.dim
    limit = settings.limit or fn * dim
    spp = settings.scout_period or fn * dim
    lo, hi = problem.lower, problem.upper
    span = hi - lo
    X = lo + rng.random((fn, dim)) * span
    for i, x0 in enumerate(initial[:fn]):
        X[i] = np.clip(x0, lo, hi)
    ev = problem.evaluate(X)
    f, v = ev.times.copy(), ev.violations.copy()
    nfev = fn
    trials = np.zeros(fn, dtype=np.int64)
    best = deb_best_index(f, v)
    bx, bfv = X[best].copy(), np.array([f[best], v[best]])  # best ever, updated in place
    history = [(nfev, bfv[0] if bfv[1] == 0 else np.inf)]
    rows = np.arange(fn)

    def neighbours(src: np.ndarray) -> np.ndarray:
        k = rng.integers(0, fn - 1, size=src.size)
        k = k + (k >= src)  # any source but itself
        phi = rng.uniform(-1.0, 1.0, size=(src.size, dim))
        mask = rng.random((src.size, dim)) < settings.modification_rate
        mask[np.arange(src.size), rng.integers(0, dim, size=src.size)] = True  # change at least one
        cand = np.where(mask, X[src] + phi * (X[src] - X[k]), X[src])
        return np.clip(cand, lo, hi)

    def select(src: np.ndarray, cand: np.ndarray) -> None:
        e = problem.evaluate(cand)
        greedy_select(X, f, v, trials, src, cand, e.times, e.violations, bx, bfv)

    nit = 0
    last_improved, reference = 0, bfv[0] if bfv[1] == 0 else np.inf  # for the stall rule
    passed, failed_at = None, None  # the last (feasible) best that passed the audit (x, f, nit); where one failed
    if audit is not None and bfv[1] == 0 and audit.passes(bx):
        passed = (bx.copy(), float(bfv[0]), 0)
    while not termination.done(nit, bfv[0], bfv[1] == 0, last_improved):
        nit += 1
        select(rows, neighbours(rows))                          # employed bees
        prob = _onlooker_probabilities(f, v)
        chosen = rng.choice(fn, size=fn, p=prob / prob.sum())   # onlookers
        select(chosen, neighbours(chosen))
        nfev += 2 * fn
        if nit % spp == 0:                                      # one scout per period
            worst = int(np.argmax(trials))
            if trials[worst] > limit:
                X[worst] = lo + rng.random(dim) * span
                e = problem.evaluate(X[worst][None, :])
                f[worst], v[worst], trials[worst] = e.times[0], e.violations[0], 0
                nfev += 1
                if deb_better(f[worst], v[worst], bfv[0], bfv[1]):
                    bx[:], bfv[:] = X[worst], (f[worst], v[worst])
        if bfv[1] == 0 and bfv[0] < reference * (1.0 - termination.stall_rtol):
            last_improved, reference = nit, bfv[0]
        if nit % progress_every == 0:
            history.append((nfev, bfv[0] if bfv[1] == 0 else np.inf))
            if progress:
                progress(nit, float(bfv[0]), bool(bfv[1] == 0))
        if audit is not None and nit % audit.every == 0 and bfv[1] == 0 and \
                (passed is None or bfv[0] < passed[1]):
            if audit.passes(bx):
                passed = (bx.copy(), float(bfv[0]), nit)
            elif passed is not None:
                failed_at = nit
                bx[:], bfv[:] = passed[0], (passed[1], 0.0)
                break
    bf, bv = float(bfv[0]), float(bfv[1])
    if failed_at is not None:
        status, message = Status.AUDIT_FAILED, (f"the best failed the audit at cycle {failed_at}: kept the last "
                                                f"that passed, from cycle {passed[2]}")
    elif termination.reached_target(bf, bv == 0):
        status, message = Status.LOWER_BOUND, f"reached the lower bound after {nit} cycles"
    elif termination.stalled(nit, last_improved, bv == 0) and nit < termination.max_iterations:
        status, message = Status.STALLED, f"no improvement over {nit - last_improved} cycles (stopped at {nit})"
    elif bv == 0:
        status, message = Status.FEASIBLE, f"best feasible solution after {nit} cycles"
    else:
        status, message = Status.INFEASIBLE, f"no feasible solution in {nit} cycles"
    return OptimizeResult(bx, float(bf), float(bv), nfev, nit, status, message, history, X.copy())


def _onlooker_probabilities(f: np.ndarray, v: np.ndarray) -> np.ndarray:
    """K&A 2011: feasible 0.5 + 0.5 fit / sum(fit); infeasible 0.5 (1 - viol / sum(viol))."""
    feas = v == 0
    fit = _fitness(f)
    p = np.empty(f.size)
    sf = fit[feas].sum()
    p[feas] = 0.5 + 0.5 * (fit[feas] / sf if sf > 0 else 0.0)
    sv = v[~feas].sum()
    p[~feas] = 0.5 * (1.0 - (v[~feas] / sv if sv > 0 else 0.0))
    return np.maximum(p, 1e-12)
