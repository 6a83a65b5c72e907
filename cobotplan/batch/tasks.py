"""One task per move: its seed from SeedSequence.spawn and the key it is cached under."""
import hashlib
import json
from dataclasses import asdict, dataclass
from typing import Iterable

import numpy as np

from cobotplan import __version__
from cobotplan._kernel_cache import source_digest
from cobotplan.model.cell import Cell, Move
from cobotplan.optimize.abc import ABCSettings
from cobotplan.planning.plan import AUTO_CONTROL_POINTS, PlanSettings, ProgressFn, plan_move
from cobotplan.planning.results import MovePlan


@dataclass(frozen=True)
class Task:
    cell: str
    move: Move
    bounds: np.ndarray
    settings: PlanSettings
    seed: np.random.SeedSequence
    key: str  # hash of the cell, the move, the settings, the seed, the known routes, the version and the source
    known_routes: tuple[np.ndarray, ...] = ()  # collision-free polylines another planner found (compare's RRT*)

    @property
    def label(self) -> str:
        return f"{self.cell}/{self.move.name}"


def plan_settings(cell: Cell, iterations: int | None = None) -> PlanSettings:
    o, sp = cell.config.optimizer, cell.config.spline
    fn = o.colony_size // 2
    iterations = iterations or o.iterations
    levels = AUTO_CONTROL_POINTS if sp.control_points == "auto" else (sp.control_points,)
    return PlanSettings(control_points=tuple(n for n in levels if n >= sp.order) or (sp.order,), order=sp.order, check_points=cell.config.check_points,
                        iterations=iterations,
                        abc=ABCSettings(food_sources=fn, modification_rate=o.modification_rate, limit=o.limit,
                                        scout_period=o.scout_period),
                        restarts=o.restarts, nelder_mead_evaluations=o.nelder_mead_evaluations,
                        densify_iterations=max(iterations // 10, 1), stall_iterations=o.stall_iterations)


def _key(cell: Cell, move: Move, settings: PlanSettings, seed: np.random.SeedSequence,
         routes: tuple[np.ndarray, ...] = ()) -> str:
    content = {"cell": cell.fingerprint(), "move": move.name, "settings": asdict(settings),
               "seed": [seed.entropy, list(seed.spawn_key)], "version": __version__, "source": source_digest()}
    if routes:  # absent otherwise, so plain optimize runs keep their keys
        content["routes"] = [np.asarray(r, dtype=float).round(12).tolist() for r in routes]
    text = json.dumps(content, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def tasks_for(cell: Cell, seed: int, iterations: int | None = None, only: Iterable[str] | None = None,
              known_routes: dict[str, tuple[np.ndarray, ...]] | None = None) -> list[Task]:
    """One task per move; move k always gets the k-th child of the root seed, whatever is selected."""
    children = np.random.SeedSequence(seed).spawn(len(cell.moves))
    chosen = set(only) if only else None
    settings = plan_settings(cell, iterations)
    routes = known_routes or {}
    return [Task(cell.name, m, cell.bounds, settings, s, _key(cell, m, settings, s, routes.get(m.name, ())),
                 routes.get(m.name, ()))
            for m, s in zip(cell.moves, children) if chosen is None or m.name in chosen]


def run_task(task: Task, progress: ProgressFn | None = None) -> MovePlan:
    return plan_move(task.move, task.bounds, task.settings, task.seed, progress, task.known_routes)
