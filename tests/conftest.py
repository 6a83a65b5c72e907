import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from cobotplan.profile.limits import Limits

# Size of the seeded random suites: COBOTPLAN_SUITE_SIZE=100000 make test for a longer run.
SUITE_SIZE = int(os.environ.get("COBOTPLAN_SUITE_SIZE", "10000"))

PAPER = Limits()


def _controller_of_workers(config) -> bool:
    """This process hands tests to pytest-xdist workers (make test), it runs none itself."""
    return not hasattr(config, "workerinput") and bool(config.getoption("numprocesses", default=None))


def pytest_configure(config):
    """Under xdist, compile the kernels once (tests/warm_kernels.py, two processes) before the workers
    start, so that they load them from the cache instead of each compiling them at once."""
    if _controller_of_workers(config) and os.environ.get("COBOTPLAN_WARM_KERNELS", "1") != "0":
        warm = Path(__file__).with_name("warm_kernels.py")
        subprocess.run([sys.executable, str(warm)], check=False)


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    """The suite's wall time from `make test`'s start (COBOTPLAN_SUITE_START), before pytest's last line."""
    start = os.environ.get("COBOTPLAN_SUITE_START")
    if start and not hasattr(config, "workerinput"):
        wall = time.time() - float(start)
        terminalreporter.write_line(f"make test: the suite took {int(wall // 60)} min {wall % 60:.0f} s wall "
                                    "(kernel compilation included)")


def pytest_collection_modifyitems(config, items):
    """For pytest-xdist's `--dist loadgroup` (make test): a module runs on one worker, so its module
    fixtures run once and its tests in file order; the modules that share the session's batch_runs run
    together, so it is computed once."""
    shares_batch = {item.module.__name__ for item in items if "batch_runs" in getattr(item, "fixturenames", ())}
    for item in items:
        module = item.module.__name__
        item.add_marker(pytest.mark.xdist_group("batch_runs" if module in shares_batch else module))


@pytest.fixture
def rng():
    return np.random.default_rng(20240816)


@pytest.fixture
def paper_limits():
    return PAPER


from support import batch_runs  # noqa: E402,F401 - a shared session fixture
