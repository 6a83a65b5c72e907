"""`cobotplan verify`: written trajectories re-checked against the limits and the cell."""
from pathlib import Path

import numpy as np

from cobotplan.errors import InputError
from cobotplan.output.files import read_table
from cobotplan.profile.limits import Limits
from cobotplan.verification.checks import VerifyReport, verify_setpoints


def trajectory_files(target: Path) -> list[Path]:
    """A results directory's trajectories (trajectories/*.csv and, after compare, compare/trajectories/*/*.csv)
    or one CSV."""
    target = Path(target)
    if target.is_dir():
        return sorted((target / "trajectories").glob("*.csv")) + \
            sorted((target / "compare" / "trajectories").glob("*/*.csv"))
    return [target] if target.is_file() else []


def verify_files(files: list[Path], cell=None, limits: Limits | None = None) -> dict[str, VerifyReport]:
    """Each file is named <move>.csv; with a cell, its move's limits, keep-outs and end points apply."""
    moves = {m.name: m for m in cell.moves} if cell is not None else {}
    out = {}
    for f in files:
        t = read_table(f, ("t", "x", "y", "z"))
        xyz = np.column_stack([t["x"], t["y"], t["z"]])
        label = f"{f.stem} ({f.parent.name})" if f.parent.parent.name == "trajectories" else f.stem
        move = moves.get(f.stem)
        if cell is not None and move is None:
            raise InputError(str(f), f.stem, "no move of that name in the cell")
        if move is not None:
            out[label] = verify_setpoints(t["t"], xyz, move.limits, move.keepouts, move.start, move.end)
        else:
            out[label] = verify_setpoints(t["t"], xyz, limits or Limits())
    return out


def verify_target(target: Path, cell_yaml: Path | None, limits: Limits | None) -> dict[str, VerifyReport]:
    files = trajectory_files(target)
    if not files:
        raise InputError(str(target), str(target), "no trajectory CSV found")
    cell = None
    if cell_yaml is not None:
        from cobotplan.model.cell import load_cell

        cell = load_cell(cell_yaml)
    return verify_files(files, cell, limits)
