"""Where numba caches the compiled kernels: one directory per version of the kernel sources.

numba invalidates a cached function when its own file changes, but not when a
kernel it calls (in another file) does, so a stale caller could run old code.
Keying the cache directory by a hash of every compiled source file makes any
kernel change start from a clean cache. Set NUMBA_CACHE_DIR to override.
"""
import hashlib
import os
from pathlib import Path

PACKAGE = Path(__file__).parent


def kernel_sources() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py") if "@njit" in p.read_text(encoding="utf-8"))


def cache_dir() -> Path:
    digest = hashlib.sha256()
    for p in kernel_sources():
        digest.update(p.relative_to(PACKAGE).as_posix().encode())
        digest.update(p.read_bytes())
    root = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "cobotplan"
    return root / f"numba-{digest.hexdigest()[:16]}"


def configure() -> None:
    if "NUMBA_CACHE_DIR" not in os.environ:
        os.environ["NUMBA_CACHE_DIR"] = str(cache_dir())
