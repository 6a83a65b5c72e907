import os

import numpy as np
import pytest

from cobotplan.profile.limits import Limits

# Size of the seeded random suites: COBOTPLAN_SUITE_SIZE=100000 make test for a longer run.
SUITE_SIZE = int(os.environ.get("COBOTPLAN_SUITE_SIZE", "10000"))

PAPER = Limits()


@pytest.fixture
def rng():
    return np.random.default_rng(20240816)


@pytest.fixture
def paper_limits():
    return PAPER


from support import batch_runs  # noqa: E402,F401 - a shared session fixture
