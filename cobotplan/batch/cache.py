"""Finished moves on disk, so that a killed run resumes without recomputing them.

One file per move, named by the task's key and written atomically: a run killed at any moment leaves
either a whole entry or none. Stale temporary files from a killed write are swept by the next run
(output.files.sweep_temporaries, when it takes the results lock).

A results folder may come from someone else: an entry is untrusted input. It is read by an unpickler that
builds only the plan's own types, numpy's arrays and plain data (a crafted pickle cannot name a function
to call), anything it cannot read is a miss, and an entry must be the plan of the move and seed its key
was made for (one move's entry copied under another's key was served).
"""
import io
import pickle
from pathlib import Path

from cobotplan.output.files import write_atomic
from cobotplan.planning.results import MovePlan

# what a plan's pickle names besides the package's own data types: numpy's array and scalar builders
_NUMPY = frozenset({("numpy", "dtype"), ("numpy", "ndarray")} | {
    (f"numpy.{core}.{module}", name) for core in ("core", "_core")
    for module, name in (("multiarray", "scalar"), ("multiarray", "_reconstruct"), ("numeric", "_frombuffer"))})
_BUILTINS = frozenset({"list", "dict", "tuple", "set", "frozenset", "float", "int", "complex", "bool", "str",
                       "bytes", "bytearray"})


class _PlanUnpickler(pickle.Unpickler):
    def find_class(self, module: str, name: str):
        trusted = ((module, name) in _NUMPY or (module == "builtins" and name in _BUILTINS)
                   or (module.startswith("cobotplan.") and name[:1].isupper()))   # a data type, never a function
        if not trusted:
            raise pickle.UnpicklingError(f"{module}.{name} is not part of a plan")
        return super().find_class(module, name)


class MoveCache:
    def __init__(self, root: Path):
        self.root = Path(root)

    def _file(self, key: str) -> Path:
        return self.root / f"{key}.pkl"

    def get(self, key: str, move: str | None = None, seed: list[int] | None = None) -> MovePlan | None:
        """The plan stored under key, if it is one and (given them) the plan of this move and seed."""
        try:
            with open(self._file(key), "rb") as fh:
                plan = _PlanUnpickler(io.BytesIO(fh.read())).load()
        except Exception:  # noqa: BLE001 - unreadable, truncated, random bytes, a crafted pickle: a miss
            return None
        if not isinstance(plan, MovePlan):
            return None
        if (move is not None and plan.move != move) or (seed is not None and list(plan.seed) != list(seed)):
            return None   # another move's entry under this key
        return plan

    def put(self, key: str, plan: MovePlan) -> None:
        write_atomic(self._file(key), pickle.dumps(plan, protocol=pickle.HIGHEST_PROTOCOL))
