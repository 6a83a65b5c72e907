"""Nelder-Mead refinement (scipy) of a feasible point, with the violation as a hard barrier."""
import numpy as np
from scipy.optimize import minimize

from cobotplan.optimize.result import OptimizeResult, Status

BARRIER = 1e12


def refine(problem, x0: np.ndarray, max_evaluations: int, step: float = 0.01) -> OptimizeResult:
    e0 = problem.evaluate(x0[None, :])
    f0, v0 = float(e0.times[0]), float(e0.violations[0])
    if max_evaluations <= 0 or v0 > 0:
        return OptimizeResult(x0, f0, v0, 1, 0, Status.FEASIBLE if v0 == 0 else Status.INFEASIBLE,
                              "not refined: start point infeasible" if v0 > 0 else "not refined")

    def objective(x):
        e = problem.evaluate(x[None, :])
        return float(e.times[0]) if e.violations[0] == 0 else BARRIER

    simplex = np.vstack([x0] + [x0 + step * np.eye(x0.size)[i] for i in range(x0.size)])
    simplex = np.clip(simplex, problem.lower, problem.upper)
    res = minimize(objective, x0, method="Nelder-Mead",
                   bounds=list(zip(problem.lower, problem.upper)),
                   options={"maxfev": max_evaluations, "initial_simplex": simplex, "xatol": 1e-7, "fatol": 1e-7})
    if res.fun < f0:
        return OptimizeResult(res.x, float(res.fun), 0.0, int(res.nfev) + 1, int(res.nit), Status.FEASIBLE,
                              str(res.message))
    return OptimizeResult(x0, f0, 0.0, int(res.nfev) + 1, int(res.nit), Status.FEASIBLE, "no improvement")
