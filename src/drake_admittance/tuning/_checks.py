"""Input checks and small helpers shared by the tuning modules (pure numpy)."""

from __future__ import annotations

import numpy as np

from drake_admittance.core._validate import scalar

#: Shortest log accepted by :func:`~drake_admittance.tuning.tune_threshold`, in seconds
#: (N · sample_period).
MIN_DURATION_S = 60.0

#: Relative slack on the 60 s rule and absolute slack (s) on the run rule, so that e.g.
#: 60 000 samples at 1 ms or 200 samples at 1 ms are not rejected by float rounding.
_REL_TOL = 1e-9


def _as_sample(x, name: str = "x") -> np.ndarray:
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name} must be a 1-D array of real numbers: {e}") from None
    if a.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got an array of shape {a.shape}")
    if a.size == 0:
        raise ValueError(f"{name} is empty")
    bad = ~np.isfinite(a)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"{name} holds {int(bad.sum())} non-finite value(s) (first at index {i}: {a[i]})"
        )
    return a


def _check_real(value, name: str) -> float:
    """A finite float of any sign (the rule: :func:`drake_admittance.core._validate.scalar`)."""
    return scalar(name, value, positive=False)


def _longest_run(mask: np.ndarray) -> tuple[int, int]:
    """(length, start index) of the longest run of True in ``mask``; (0, -1) if none."""
    if not mask.any():
        return 0, -1
    edges = np.diff(mask.view(np.int8), prepend=np.int8(0), append=np.int8(0))
    starts = np.flatnonzero(edges == 1)
    ends = np.flatnonzero(edges == -1)
    lengths = ends - starts
    k = int(np.argmax(lengths))
    return int(lengths[k]), int(starts[k])
