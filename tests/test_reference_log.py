"""The closed loop's behaviour, pinned: fig2's first seconds must reproduce the stored
reference log bit for bit (every array, ``np.array_equal``).

A change that means to alter behaviour regenerates the reference on purpose with
``python tests/make_reference.py`` and says so in its commit message.
"""

import pathlib
import sys

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from conftest import fig2_run  # noqa: E402
from make_reference import REFERENCE_DURATION, REFERENCE_PATH, reference_scenario  # noqa: E402


@pytest.mark.slow
def test_fig2_reproduces_the_stored_reference_bit_for_bit():
    stored = np.load(REFERENCE_PATH)
    assert np.any(stored["detected"]), "the reference must cover a detection"
    assert not np.all(stored["inertia"] == stored["inertia"][0]), "and an adaptation"
    run = fig2_run(REFERENCE_DURATION)  # the run other modules share ...
    assert run.scenario == reference_scenario()  # ... is the one make_reference.py stores
    arrays = run.arrays
    assert sorted(arrays) == sorted(stored.files)
    differ = [k for k in stored.files if not np.array_equal(arrays[k], stored[k])]
    assert not differ, f"arrays differ from {REFERENCE_PATH.name}: {differ}"
