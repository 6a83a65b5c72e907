"""`cobotplan verify`: written trajectories re-checked against the limits and the cell."""
from pathlib import Path

import numpy as np

from cobotplan.errors import InputError
from cobotplan.io import read_table
from cobotplan.limits import Limits
from cobotplan.verify import VerifyReport, verify_setpoints


def verify_target(target: Path, cell_yaml: Path | None, limits: Limits | None) -> dict[str, VerifyReport]:
    target = Path(target)
    files = sorted((target / "trajectories").glob("*.csv")) if target.is_dir() else [target]
    if not files or (not target.is_dir() and not target.is_file()):
        raise InputError(str(target), str(target), "no trajectory CSV found")
    moves = {}
    if cell_yaml is not None:
        from cobotplan.cell import load_cell

        moves = {m.name: m for m in load_cell(cell_yaml).moves}
    out = {}
    for f in files:
        t = read_table(f, ("t", "x", "y", "z"))
        xyz = np.column_stack([t["x"], t["y"], t["z"]])
        move = moves.get(f.stem)
        if cell_yaml is not None and move is None:
            raise InputError(str(f), f.stem, "no move of that name in the cell")
        if move is not None:
            out[f.stem] = verify_setpoints(t["t"], xyz, move.limits, move.keepouts, move.start, move.end)
        else:
            out[f.stem] = verify_setpoints(t["t"], xyz, limits or Limits())
    return out
