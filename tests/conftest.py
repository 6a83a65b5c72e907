import os

import numpy as np
import pytest

from cobotplan.profile.limits import Limits

# Size of the seeded random suites: COBOTPLAN_SUITE_SIZE=100000 make test for a longer run.
SUITE_SIZE = int(os.environ.get("COBOTPLAN_SUITE_SIZE", "10000"))

PAPER = Limits()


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
