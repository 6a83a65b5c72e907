"""Where numba caches the compiled kernels: one directory per version of the kernel sources.

numba invalidates a cached function when its own file changes, but not when a
kernel it calls (in another file) does, so a stale caller could run old code.
Keying the cache directory by a hash of every compiled source file makes any
kernel change start from a clean cache. Set NUMBA_CACHE_DIR to override.
"""
import hashlib
import os
from functools import lru_cache
from pathlib import Path

PACKAGE = Path(__file__).parent


def kernel_sources() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py") if "@njit" in p.read_text(encoding="utf-8"))


def digest(paths: list[Path]) -> str:
    """A hash of these package files' names and contents."""
    h = hashlib.sha256()
    for p in paths:
        h.update(p.relative_to(PACKAGE).as_posix().encode())
        h.update(p.read_bytes())
    return h.hexdigest()[:16]


@lru_cache(maxsize=1)
def source_digest() -> str:
    """A hash of every source file of the package: results computed by other code never match it."""
    return digest(sorted(PACKAGE.rglob("*.py")))


def user_cache_root() -> Path:
    """cobotplan's folder of the user's cache (XDG_CACHE_HOME, else ~/.cache): what `make clean` removes."""
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "cobotplan"


def store(path: Path, data: bytes) -> None:
    """Write a file of the user's cache atomically (a temporary file beside it, then renamed): a reader never
    sees half of it. A cache that cannot be written only makes the next run slower, so failures are dropped."""
    import tempfile

    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except OSError:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)


def cache_dir() -> Path:
    return user_cache_root() / f"numba-{digest(kernel_sources())}"


def configure() -> None:
    if "NUMBA_CACHE_DIR" not in os.environ:
        os.environ["NUMBA_CACHE_DIR"] = str(cache_dir())
