"""Argument validation shared by the parameter dataclasses (pure Python/numpy).

Every failure raises ``ValueError`` whose message starts with the argument's name, so a
user can tell at once which argument is wrong and why.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


def scalar(name: str, value, *, positive: bool = True, allow_zero: bool = False) -> float:
    """A finite float; positive (or non-negative with ``allow_zero``) when asked."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name}: must be finite, got {x}")
    if positive and not (x > 0 or (allow_zero and x == 0)):
        rule = "non-negative" if allow_zero else "positive"
        raise ValueError(f"{name}: must be {rule}, got {x}")
    return x


def forgetting_factor(name: str, value) -> float:
    """A forgetting factor ``β ∈ (0, 1]`` per period (eq. 24)."""
    beta = scalar(name, value)
    if not 0.0 < beta <= 1.0:
        raise ValueError(f"{name}: β must lie in (0, 1], got {beta}")
    return beta


def vector6(name: str, value, *, positive: bool = True, allow_zero: bool = False) -> tuple:
    """A 6-vector of finite floats (rotational part first), as a tuple."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected 6 numbers, got {value!r}") from None
    if arr.shape != (6,):
        raise ValueError(f"{name}: expected 6 values [rx, ry, rz, x, y, z], got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: must be finite, got {arr.tolist()}")
    if positive:
        bad = ~(arr > 0) if not allow_zero else ~(arr >= 0)
        if bad.any():
            rule = "non-negative" if allow_zero else "positive"
            raise ValueError(
                f"{name}: every component must be {rule}, got {arr.tolist()} "
                f"(component {int(np.argmax(bad))})"
            )
    return tuple(float(v) for v in arr)


def bools6(name: str, value: Sequence) -> tuple:
    """Six booleans (which DOFs are active)."""
    try:
        items = tuple(value)
    except TypeError:
        raise ValueError(f"{name}: expected 6 booleans, got {value!r}") from None
    if len(items) != 6:
        raise ValueError(f"{name}: expected 6 booleans [rx, ry, rz, x, y, z], got {len(items)}")
    out = []
    for v in items:
        if isinstance(v, bool | np.bool_) or v in (0, 1):
            out.append(bool(v))
        else:
            raise ValueError(f"{name}: expected booleans, got {v!r}")
    if not any(out):
        raise ValueError(f"{name}: at least one DOF must be active")
    return tuple(out)


#: the names of the six components, in the 6-vector order (rotation first, as Drake's
#: SpatialVelocity and SpatialForce)
DOF_NAMES = ("rx", "ry", "rz", "x", "y", "z")

#: how far from 1 the weights may sum, as written: thirds rounded to 4 decimals sum to 0.9999
WEIGHT_SUM_TOLERANCE = 1e-3


def weights6(name: str, value) -> tuple:
    """Six non-negative weights that sum to 1 (eq. 19), returned divided by their sum.

    A sum within ``WEIGHT_SUM_TOLERANCE`` of 1 is accepted and normalized, so that a user's
    ``[0.3333, 0.3333, 0.3333]`` means thirds; the normalized weights sum to 1 (to rounding),
    which is what eq. (22)'s budget argument (Σα ≤ 1) needs. Anything farther is a mistake
    (a weight on a DOF left out, a missing one) and raises.
    """
    w = vector6(name, value, positive=True, allow_zero=True)
    total = math.fsum(w)
    if abs(total - 1.0) > WEIGHT_SUM_TOLERANCE:
        raise ValueError(
            f"{name}: must sum to 1 (eq. 19; within {WEIGHT_SUM_TOLERANCE:g}), got sum {total!r}"
        )
    return tuple(x / total for x in w)
