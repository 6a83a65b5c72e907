"""A cell's moves through an injected runner (joblib here; the optimiser never sees it)."""
from dataclasses import dataclass
from typing import Callable, Iterable

import numpy as np

from cobotplan.cell import Cell, Move
from cobotplan.optimize.abc import ABCSettings
from cobotplan.planning import MovePlan, PlanSettings, plan_move


@dataclass(frozen=True)
class Task:
    move: Move
    bounds: np.ndarray
    settings: PlanSettings
    seed: np.random.SeedSequence


def plan_settings(cell: Cell, iterations: int | None = None) -> PlanSettings:
    o, sp = cell.config.optimizer, cell.config.spline
    fn = o.colony_size // 2
    iterations = iterations or o.iterations
    return PlanSettings(sp.control_points, sp.order, cell.config.check_points, iterations,
                        ABCSettings(fn, o.modification_rate, o.limit, o.scout_period), o.restarts,
                        o.nelder_mead_evaluations, densify_iterations=max(iterations // 10, 1))


def tasks_for(cell: Cell, seed: int, iterations: int | None = None, only: Iterable[str] | None = None) -> list[Task]:
    """One task per move; move k always gets the k-th child of the root seed, whatever is selected."""
    children = np.random.SeedSequence(seed).spawn(len(cell.moves))
    chosen = set(only) if only else None
    settings = plan_settings(cell, iterations)
    return [Task(m, cell.bounds, settings, s) for m, s in zip(cell.moves, children) if chosen is None or m.name in chosen]


def run_task(task: Task) -> MovePlan:
    return plan_move(task.move, task.bounds, task.settings, task.seed)


def joblib_runner(jobs: int) -> Callable[[list[Task]], Iterable[MovePlan]]:
    def run(tasks: list[Task]):
        from joblib import Parallel, delayed

        if jobs == 1:
            return (run_task(t) for t in tasks)
        return Parallel(n_jobs=jobs, return_as="generator_unordered")(delayed(run_task)(t) for t in tasks)

    return run
