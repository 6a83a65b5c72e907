"""cobotplan: minimum-time, jerk-limited, collision-free paths for cobot cells."""
from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("cobotplan")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"
