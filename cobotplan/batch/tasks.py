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
from cobotplan.planning.plan import MovePlan, PlanSettings, ProgressFn, plan_move


@dataclass(frozen=True)
class Task:
    cell: str
    move: Move
    bounds: np.ndarray
    settings: PlanSettings
    seed: np.random.SeedSequence
    key: str  # hash of the cell, the move, the settings, the seed, the version and the source code

    @property
    def label(self) -> str:
        return f"{self.cell}/{self.move.name}"


def plan_settings(cell: Cell, iterations: int | None = None) -> PlanSettings:
    o, sp = cell.config.optimizer, cell.config.spline
    fn = o.colony_size // 2
    iterations = iterations or o.iterations
    return PlanSettings(n_ctrl=sp.control_points, order=sp.order, check_points=cell.config.check_points,
                        iterations=iterations,
                        abc=ABCSettings(food_sources=fn, modification_rate=o.modification_rate, limit=o.limit,
                                        scout_period=o.scout_period),
                        restarts=o.restarts, nelder_mead_evaluations=o.nelder_mead_evaluations,
                        densify_iterations=max(iterations // 10, 1))


def _key(cell: Cell, move: Move, settings: PlanSettings, seed: np.random.SeedSequence) -> str:
    text = json.dumps({"cell": cell.fingerprint(), "move": move.name, "settings": asdict(settings),
                       "seed": [seed.entropy, list(seed.spawn_key)], "version": __version__,
                       "source": source_digest()}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def tasks_for(cell: Cell, seed: int, iterations: int | None = None, only: Iterable[str] | None = None) -> list[Task]:
    """One task per move; move k always gets the k-th child of the root seed, whatever is selected."""
    children = np.random.SeedSequence(seed).spawn(len(cell.moves))
    chosen = set(only) if only else None
    settings = plan_settings(cell, iterations)
    return [Task(cell.name, m, cell.bounds, settings, s, _key(cell, m, settings, s))
            for m, s in zip(cell.moves, children) if chosen is None or m.name in chosen]


def run_task(task: Task, progress: ProgressFn | None = None) -> MovePlan:
    return plan_move(task.move, task.bounds, task.settings, task.seed, progress)
