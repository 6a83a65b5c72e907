"""File input and output: atomic writes and setpoint/point CSVs."""
import csv
import io
import json
import os
import tempfile
from functools import lru_cache
from pathlib import Path

import numpy as np

from cobotplan.errors import InputError


TEMP_SUFFIX = ".tmp"


@lru_cache(maxsize=1)
def _umask() -> int:
    """The process umask, read once at the first write: from /proc where it can be read without
    changing it, else by setting and restoring it."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except OSError:
        pass
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomic(path: Path, text: str | bytes) -> None:
    """Write to a temporary file beside `path`, then rename it: readers never see half a file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    mode = "wb" if isinstance(text, bytes) else "w"
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=TEMP_SUFFIX, dir=path.parent)
    try:
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; results are ordinary files
        with os.fdopen(fd, mode) as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise




def sweep_temporaries(root: Path) -> int:
    """Delete what killed writes left behind (write_atomic's temporaries) under root."""
    root = Path(root)
    if not root.is_dir():
        return 0
    stale = [p for p in root.rglob(f".*{TEMP_SUFFIX}") if p.is_file()]
    for p in stale:
        p.unlink(missing_ok=True)
    return len(stale)


def write_json(path: Path, data) -> None:
    write_atomic(path, json.dumps(data, indent=2, sort_keys=True) + "\n")


def table_csv(columns, rows: np.ndarray) -> str:
    """CSV text with full float precision (%.17g), so that re-reading loses nothing."""
    buf = io.StringIO()
    buf.write(",".join(columns) + "\n")
    for row in np.asarray(rows):
        buf.write(",".join(format(float(x), ".17g") for x in row) + "\n")
    return buf.getvalue()


def read_table(path: Path, required: tuple[str, ...]) -> dict[str, np.ndarray]:
    """Read a numeric CSV with a header; every problem is an InputError naming the file."""
    path = Path(path)
    field = str(path)
    if not path.is_file():
        raise InputError(field, str(path), "no such file")
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(field, str(path), f"cannot be read as text ({exc.__class__.__name__})") from None
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise InputError(field, "", "the file is empty")
    reader = csv.reader(lines)
    header = [h.strip().lower() for h in next(reader)]
    missing = [c for c in required if c not in header]
    if missing:
        raise InputError(f"{field} header", ",".join(header)[:60], f"missing column(s) {','.join(missing)}")
    idx = [header.index(c) for c in required]
    values = []
    for lineno, row in enumerate(reader, start=2):
        try:
            values.append([float(row[i]) for i in idx])
        except (ValueError, IndexError):
            raise InputError(f"{field} line {lineno}", ",".join(row)[:60], "not a row of numbers") from None
    if not values:
        raise InputError(field, "", "no data rows")
    arr = np.array(values)
    bad = ~np.isfinite(arr)
    if bad.any():
        r, c = np.argwhere(bad)[0]
        raise InputError(f"{field} line {r + 2} column {required[c]}", arr[r, c], "must be finite")
    return {c: arr[:, i] for i, c in enumerate(required)}


def read_points(path: Path) -> np.ndarray:
    t = read_table(path, ("x", "y", "z"))
    return np.column_stack([t["x"], t["y"], t["z"]])
