"""The package's one entry to numba: its kernel cache is configured on first use.

Every compiled module imports `njit` from here, so `import cobotplan` (the CLI's
--help, config validation) neither loads numba nor hashes the kernel sources;
the first kernel module imported does both, before numba reads its settings.
"""
import sys

from cobotplan import _kernel_cache

_kernel_cache.configure()
if "numba" in sys.modules:  # imported by someone else first: let it see the cache directory
    from numba.core import config as _numba_config

    _numba_config.reload_config()

from numba import njit  # noqa: E402 - after the cache directory is set

__all__ = ["njit"]
