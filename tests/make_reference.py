"""Regenerate ``tests/data/fig2_reference.npz``, the stored log that
``tests/test_reference_log.py`` compares within a measured tolerance (and, opt-in on the
machine that wrote it, bit for bit).

Run it ON PURPOSE only, when a change is meant to alter the closed loop's behaviour, and
say so in the commit message::

    PYTHONPATH=src python tests/make_reference.py

The reference is the shipped ``fig2`` scenario cut to :data:`REFERENCE_DURATION` s: long
enough to cover the first stiffening (it starts at 2 s) and its detection.
"""

import pathlib
import sys

import numpy as np

REFERENCE_DURATION = 3.0  # s, simulated: fig2's first episode starts at 2.0 s
REFERENCE_PATH = pathlib.Path(__file__).parent / "data" / "fig2_reference.npz"


def reference_scenario():
    """The shipped fig2 cut to :data:`REFERENCE_DURATION` s."""
    from drake_admittance.scenario import load_scenario, with_overrides

    return with_overrides(load_scenario("fig2"), duration=REFERENCE_DURATION)


def reference_arrays() -> dict:
    """The arrays of the reference run, as ``run_scenario`` logs them."""
    from drake_admittance.simulation import run_scenario

    return run_scenario(reference_scenario(), progress=False).arrays


def main() -> int:
    arrays = reference_arrays()
    if not np.any(arrays["detected"]):
        print("the reference run detects nothing: lengthen REFERENCE_DURATION", file=sys.stderr)
        return 1
    REFERENCE_PATH.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(REFERENCE_PATH, **arrays)
    print(f"wrote {REFERENCE_PATH} ({REFERENCE_PATH.stat().st_size} bytes, {len(arrays)} arrays)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
