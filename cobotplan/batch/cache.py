"""Finished moves on disk, so that a killed run resumes without recomputing them.

One file per move, named by the task's key and written atomically: a run killed at any moment leaves
either a whole entry or none. Stale temporary files from a killed write are swept by the next run
(output.files.sweep_temporaries, when it takes the results lock).

A results folder may come from someone else: an entry is untrusted input. It is data only (batch.codec:
JSON and npz, read against the plan's own types; nothing in it can run code), anything it cannot read
is a miss, and an entry is served only if it is the plan of the move and seed its key was made for and
its trajectory passes the move's checks again at every setpoint (one move's entry copied under another's
key was served, and counted in the cycle twice).
"""
from pathlib import Path

from cobotplan.batch.codec import EntryError, dumps, loads
from cobotplan.model.cell import Move
from cobotplan.output.files import write_atomic
from cobotplan.planning.results import MovePlan
from cobotplan.planning.stages import verify_move

SUFFIX = ".npz"


class MoveCache:
    def __init__(self, root: Path):
        self.root = Path(root)

    def _file(self, key: str) -> Path:
        return self.root / f"{key}{SUFFIX}"

    def get(self, key: str, move: Move, seed: list[int]) -> MovePlan | None:
        """The plan stored under key, if it is one, of this move and seed, and its trajectory still checks."""
        try:
            with open(self._file(key), "rb") as fh:
                header, plan = loads(fh.read())
        except (OSError, EntryError):  # missing, unreadable, truncated, random bytes, not of this format
            return None
        if header != {"key": key, "move": move.name, "seed": list(seed)}:
            return None   # another move's entry under this key
        if plan.move != move.name or list(plan.seed) != list(seed):
            return None
        if plan.best is not None and verify_move(move, plan.best.trajectory).ok != plan.best.report.ok:
            return None   # what it claims is not what its setpoints show
        return plan

    def put(self, key: str, plan: MovePlan) -> None:
        write_atomic(self._file(key), dumps(plan, {"key": key, "move": plan.move, "seed": list(plan.seed)}))
