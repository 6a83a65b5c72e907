"""`cobotplan verify`: written trajectories re-checked against the limits and the cell."""
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cobotplan.errors import InputError
from cobotplan.output.files import read_table
from cobotplan.profile.limits import Limits
from cobotplan.verification.checks import VerifyReport, verify_setpoints

OPTIMAL = "optimal"


@dataclass(frozen=True)
class VerifiedFile:
    """One trajectory file and what the checker found. method: the compare/ method folder, or optimal."""

    file: Path
    move: str
    method: str
    report: VerifyReport

    @property
    def label(self) -> str:
        return self.move if self.method == OPTIMAL else f"{self.move} ({self.method})"

    @property
    def ok(self) -> bool:
        return self.report.ok


def trajectory_files(target: Path) -> list[Path]:
    """A results directory's trajectories (trajectories/*.csv and, after compare, compare/trajectories/*/*.csv)
    or one CSV."""
    target = Path(target)
    if target.is_dir():
        return sorted((target / "trajectories").glob("*.csv")) + \
            sorted((target / "compare" / "trajectories").glob("*/*.csv"))
    return [target] if target.is_file() else []


def _method(f: Path) -> str:
    return f.parent.name if f.parent.parent.name == "trajectories" else OPTIMAL


def verify_files(files: list[Path], cell=None, limits: Limits | None = None) -> list[VerifiedFile]:
    """Each file is named <move>.csv; with a cell, its move's limits, keep-outs and end points apply."""
    moves = {m.name: m for m in cell.moves} if cell is not None else {}
    out = []
    for f in files:
        t = read_table(f, ("t", "x", "y", "z"))
        xyz = np.column_stack([t["x"], t["y"], t["z"]])
        move = moves.get(f.stem)
        if cell is not None and move is None:
            raise InputError(str(f), f.stem, "no move of that name in the cell")
        if move is not None:
            report = verify_setpoints(t["t"], xyz, move.limits, move.keepouts, move.start, move.end)
        else:
            report = verify_setpoints(t["t"], xyz, limits or Limits())
        out.append(VerifiedFile(f, f.stem, _method(f), report))
    return out


def verify_target(target: Path, cell_yaml: Path | None, limits: Limits | None) -> list[VerifiedFile]:
    files = trajectory_files(target)
    if not files:
        raise InputError(str(target), str(target), "no trajectory CSV found")
    cell = None
    if cell_yaml is not None:
        from cobotplan.model.cell import load_cell

        cell = load_cell(cell_yaml)
    return verify_files(files, cell, limits)
