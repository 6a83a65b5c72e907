"""Finished moves on disk, so that a killed run resumes without recomputing them.

One file per move, named by the task's key and written atomically: a run killed
at any moment leaves either a whole entry or none. Stale temporary files from a
killed write are swept by the next run (output.files.sweep_temporaries, when it takes the results lock).
"""
import pickle
from pathlib import Path

from cobotplan.output.files import write_atomic
from cobotplan.planning.results import MovePlan


class MoveCache:
    def __init__(self, root: Path):
        self.root = Path(root)

    def _file(self, key: str) -> Path:
        return self.root / f"{key}.pkl"

    def get(self, key: str) -> MovePlan | None:
        try:
            with open(self._file(key), "rb") as fh:
                plan = pickle.load(fh)
        except (OSError, EOFError, pickle.UnpicklingError, AttributeError, ImportError):
            return None
        return plan if isinstance(plan, MovePlan) else None

    def put(self, key: str, plan: MovePlan) -> None:
        write_atomic(self._file(key), pickle.dumps(plan, protocol=pickle.HIGHEST_PROTOCOL))
