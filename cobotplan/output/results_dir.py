"""A results directory: one run at a time, and the files on disk are exactly the files of the last run.

`results_lock` holds an exclusive lock (flock on .cobotplan.lock) for the run; a second run into the
same directory is refused with the holder's pid. `results_session` records every file the run
writes under its root (through output.files) and, when the run ends, removes the files the previous
run of the same kind wrote and this one did not: a move that became infeasible loses its old
trajectory and figures. Only files listed in the session's manifest are ever removed, so nothing a
user put there is touched.
"""
import errno
import fcntl
import json
import os
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from cobotplan.output.files import (
    OutputError,
    file_sha256,
    listen,
    make_dir,
    real_path,
    sweep_temporaries,
    unlisten,
    write_atomic,
)

LOCK_NAME = ".cobotplan.lock"
MANIFEST_NAME = ".cobotplan-files.json"

_held: dict[Path, list] = {}  # root -> [fd, depth]: the lock is re-entrant within one process


@contextmanager
def results_lock(root: Path):
    """Hold the directory for this run (created if missing). Re-entrant within the process."""
    root = real_path(root)
    if root.exists() and not root.is_dir():
        raise OutputError(str(root), str(root), "is not a directory")
    existed = root.is_dir()
    make_dir(root)
    key = root.resolve()
    if key in _held:
        _held[key][1] += 1
        try:
            yield
        finally:
            _held[key][1] -= 1
        return
    lock = root / LOCK_NAME
    try:   # never through a symlink: a planted one would have the pid written over what it points to
        fd = os.open(lock, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise OutputError(str(lock), str(lock), "is a symbolic link, not cobotplan's lock: remove it") from None
        raise OutputError(str(root), str(root), f"cannot be locked ({exc.strerror or exc})") from None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as exc:
        holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
        os.close(fd)
        if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
            raise OutputError(str(root), str(root), f"is in use by another cobotplan run (process {holder}); "
                                                    "wait for it or choose another directory") from None
        raise OutputError(str(root), str(root), f"cannot be locked ({exc.strerror or exc})") from None
    os.ftruncate(fd, 0)
    os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
    _held[key] = [fd, 1]
    try:
        sweep_temporaries(root)
        yield
    finally:
        del _held[key]
        os.ftruncate(fd, 0)  # the pid only while held: a finished directory is the same bytes every run
        if not existed and _only_lock(root):
            os.unlink(lock)  # a run that wrote nothing leaves no folder behind
            os.close(fd)
            _remove_empty(root, root.parent)
        else:
            os.close(fd)


def _only_lock(root: Path) -> bool:
    return all(p.name == LOCK_NAME or (p.is_dir() and not any(p.rglob("*"))) for p in root.iterdir())


def _remove_empty(directory: Path, stop: Path) -> None:
    """Remove the (run-created) directory's empty folders, then the directory and its parents while
    they are empty, up to (not including) stop."""
    for d in sorted((p for p in Path(directory).rglob("*") if p.is_dir()), key=lambda p: -len(p.parts)):
        if not any(d.iterdir()):
            d.rmdir()
    _prune_up(directory, stop)


def _prune_up(directory: Path, stop: Path) -> None:
    """Remove directory and then its parents while they are empty, up to (not including) stop."""
    directory, stop = Path(directory), Path(stop)
    while directory != stop and directory.is_dir() and not any(directory.iterdir()):
        directory.rmdir()
        directory = directory.parent


@dataclass
class Session:
    root: Path
    exclude: tuple[str, ...]
    written: dict[Path, str] = field(default_factory=dict)   # relative path -> sha256 of what was written
    removed: list[str] = field(default_factory=list)   # relative paths of stale files this run removed

    def record(self, path: Path) -> None:
        try:
            rel = Path(path).resolve().relative_to(self.root.resolve())
        except ValueError:
            return
        if rel.parts and rel.parts[0] not in self.exclude and rel.name != MANIFEST_NAME:
            self.written[rel] = file_sha256(Path(path))

    def files(self) -> dict[str, str]:
        return {str(p): self.written[p] for p in sorted(self.written)}


@contextmanager
def results_session(root: Path, exclude: tuple[str, ...] = ()):
    """Record what the run writes under root (but not under the excluded top-level folders); at a
    normal end, remove what the previous session wrote and this one did not, and save the list."""
    root = Path(root)
    session = Session(root, exclude)
    listen(session.record)
    try:
        yield session
    finally:
        unlisten(session.record)
    previous = _manifest(root)
    current = session.files()
    for rel in sorted(set(previous) - set(current)):
        stale = root / rel
        # only a file this tool wrote: inside root through no symlink, and still the bytes it wrote
        if _inside(stale, root) and stale.is_file() and file_sha256(stale) == previous[rel]:
            stale.unlink()
            session.removed.append(rel)
            _prune_up(stale.parent, root)
    if session.written or previous:
        write_atomic(root / MANIFEST_NAME, json.dumps(current, indent=1) + "\n")


def _inside(path: Path, root: Path) -> bool:
    """path lies under root, and neither it nor a folder between them is a symlink."""
    rel = path.relative_to(root)
    step = root
    for part in rel.parts:
        step = step / part
        if step.is_symlink():
            return False
    return True


def _manifest(root: Path) -> dict[str, str]:
    """The files the last run recorded, with their hashes ({} where there is no manifest, or an older one
    without hashes: nothing unverified is ever removed)."""
    f = root / MANIFEST_NAME
    try:
        names = json.loads(f.read_text())
    except (OSError, ValueError):
        return {}
    if not isinstance(names, dict):
        return {}
    # only plain relative paths inside root: a damaged manifest never points outside it
    return {n: h for n, h in names.items() if isinstance(n, str) and isinstance(h, str) and n
            and not Path(n).is_absolute() and ".." not in Path(n).parts}


def results_owner(path: Path) -> Path | None:
    """The results directory whose file list names path as one of its run's own files, or None."""
    path = real_path(path).resolve()
    for parent in path.parents:
        if (parent / MANIFEST_NAME).is_file() and path.relative_to(parent).as_posix() in _manifest(parent):
            return parent
    return None


def check_outputs(targets: dict[str, Path | None], page: bool = False) -> None:
    """The outputs of one command (by option): never the same file twice, never a file a results directory
    lists as its own (with page, a page over a page: animate rewrites cycle.html)."""
    seen: dict[Path, str] = {}
    for option, target in targets.items():
        if target is None:
            continue
        resolved = real_path(target).resolve()
        if resolved in seen:
            raise OutputError(option, str(target), f"is also {seen[resolved]}'s output: every output its own file")
        seen[resolved] = option
        owner = results_owner(target)
        if owner is not None and not (page and resolved.suffix == ".html"):
            raise OutputError(option, str(target), f"is a file of the results directory {owner}: refusing to "
                                                   "replace it")
