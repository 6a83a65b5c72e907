"""File input and output: atomic writes and setpoint/point CSVs."""
import csv
import fnmatch
import io
import json
import os
import re
import tempfile
from functools import lru_cache
from pathlib import Path

import numpy as np

from cobotplan.errors import InputError


# Temporary files carry this marker and the writer's pid: the sweep removes only cobotplan's own,
# and only those whose writer is gone.
TEMP_MARKER = ".cobotplan-part-"
TEMP_SUFFIX = ".tmp"


class OutputError(InputError):
    """An output path that cannot or must not be written (exit code 2, one line)."""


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


def check_output(path: Path, inputs: tuple[Path, ...] = ()) -> Path:
    """An output is a new path or a regular file, never a device, a directory or one of the inputs."""
    check_output_name(path)
    path = Path(path)
    if path.exists() or path.is_symlink():
        if not path.is_file():
            kind = "a directory" if path.is_dir() else "not a regular file (a device, pipe or socket)"
            raise OutputError(str(path), str(path), f"is {kind}: refusing to replace it")
        for source in inputs:
            if Path(source).exists() and os.path.samefile(path, source):
                raise OutputError(str(path), str(path), "is an input of this run: refusing to overwrite it")
    return path


# Writes are reported to the open results sessions (output.results_dir), which own the file lists.
_listeners: list = []


def listen(callback) -> None:
    _listeners.append(callback)


def unlisten(callback) -> None:
    _listeners.remove(callback)


def real_path(path: Path) -> Path:
    """The path the OS will use: symlinks of the existing part followed, then ".." taken as written
    (mkdir -p of a/missing/../b would otherwise leave a/missing behind)."""
    check_output_name(path)
    return Path(os.path.realpath(path))


def check_output_name(path: Path) -> None:
    if "\x00" in str(path):
        raise OutputError(str(path).replace("\x00", "\\0"), str(path), "contains a NUL byte: not a path")


def make_dir(path: Path) -> None:
    try:
        real_path(path).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(str(path), str(path), f"cannot create the directory ({exc.strerror or exc})") from None


def write_atomic(path: Path, text: str | bytes, inputs: tuple[Path, ...] = ()) -> None:
    """Write to a temporary file beside `path`, then rename it: readers never see half a file."""
    path = Path(path)
    # the parent as the OS resolves it; a symlink at the path itself is replaced, never written through
    path = real_path(path) if path.name in ("", ".", "..") else real_path(path.parent) / path.name
    check_output(path, inputs)
    make_dir(path.parent)
    mode = "wb" if isinstance(text, bytes) else "w"
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}{TEMP_MARKER}{os.getpid()}-", suffix=TEMP_SUFFIX,
                                   dir=path.parent)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; results are ordinary files
        with os.fdopen(fd, mode) as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        _discard(tmp)
        raise OutputError(str(path), str(path), f"cannot be written ({exc.strerror or exc})") from None
    except BaseException:
        _discard(tmp)
        raise
    for callback in _listeners:
        callback(path)


def _discard(tmp) -> None:
    if tmp is not None and os.path.exists(tmp):
        os.unlink(tmp)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _files_under(root: Path, pattern: str):
    """The files below root whose names match pattern. os.walk skips a folder that another process
    removes meanwhile (Path.rglob raised FileNotFoundError: `-o /tmp` while other programs use /tmp)."""
    for folder, _, names in os.walk(root):
        for name in fnmatch.filter(names, pattern):
            yield Path(folder) / name


def sweep_temporaries(root: Path) -> int:
    """Delete what killed cobotplan writes left under root: only files with cobotplan's marker whose
    writing process is gone (another run's in-flight files and the user's own files stay)."""
    root = Path(root)
    if not root.is_dir():
        return 0
    swept = 0
    for p in _files_under(root, f".*{TEMP_MARKER}*{TEMP_SUFFIX}"):
        pid = p.name.rsplit(TEMP_MARKER, 1)[1].split("-", 1)[0]
        if p.is_file() and pid.isdigit() and int(pid) != os.getpid() and not _alive(int(pid)):
            p.unlink(missing_ok=True)
            swept += 1
    return swept


def write_json(path: Path, data) -> None:
    write_atomic(path, json.dumps(data, indent=2, sort_keys=True) + "\n")


def table_csv(columns, rows: np.ndarray) -> str:
    """CSV text with full float precision (%.17g), so that re-reading loses nothing."""
    buf = io.StringIO()
    buf.write(",".join(columns) + "\n")
    for row in np.asarray(rows):
        buf.write(",".join(format(float(x), ".17g") for x in row) + "\n")
    return buf.getvalue()


# A plain decimal or scientific number (float() alone would also take "1_0"); nan and inf are read,
# to be refused below as not finite.
_NUMBER = re.compile(r"\s*[+-]?((\d+\.?\d*|\.\d+)([eE][+-]?\d+)?|nan|inf|infinity)\s*", re.IGNORECASE)


def read_table(path: Path, required: tuple[str, ...], optional: tuple[str, ...] = (),
               max_rows: int | None = None) -> dict[str, np.ndarray]:
    """Read a numeric CSV with a header; every problem is an InputError naming the file. The optional
    columns are returned when the header has them; more than max_rows data rows are refused as they come."""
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
    if len(set(header)) != len(header):
        raise InputError(f"{field} header", ",".join(header)[:60], "a column is named twice")
    wanted = required + tuple(c for c in optional if c in header)
    idx = [header.index(c) for c in wanted]
    values = []
    for lineno, row in enumerate(reader, start=2):
        if max_rows is not None and len(values) >= max_rows:
            raise InputError(field, f"{len(lines) - 1:,} rows", f"more than {max_rows:,} rows: split or thin it")
        if len(row) != len(header) or not all(_NUMBER.fullmatch(x) for x in row):
            raise InputError(f"{field} line {lineno}", ",".join(row)[:60],
                             f"not a row of {len(header)} plain numbers")
        values.append([float(row[i]) for i in idx])
    if not values:
        raise InputError(field, "", "no data rows")
    arr = np.array(values)
    bad = ~np.isfinite(arr)
    if bad.any():
        r, c = np.argwhere(bad)[0]
        raise InputError(f"{field} line {r + 2} column {wanted[c]}", arr[r, c], "must be finite")
    return {c: arr[:, i] for i, c in enumerate(wanted)}


def read_points(path: Path, max_rows: int | None = None) -> np.ndarray:
    t = read_table(path, ("x", "y", "z"), max_rows=max_rows)
    return np.column_stack([t["x"], t["y"], t["z"]])


def file_sha256(path: Path) -> str:
    """The sha256 of a file's bytes (hex)."""
    import hashlib

    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()
