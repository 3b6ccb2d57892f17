"""Helpers shared by the controller LeafSystems."""

from __future__ import annotations

import math

import numpy as np


class InvalidInputError(RuntimeError):
    """A controller input is unusable at run time (e.g. a non-positive inertia); raised from
    a discrete update to stop the simulation with the last valid state held (returning
    ``EventStatus.Failed`` from Python crashes pydrake 1.51)."""


class NonFiniteInputError(InvalidInputError):
    """A controller input held NaN or inf (a special :class:`InvalidInputError`)."""


def checked(system, port, context) -> np.ndarray:
    """``port.Eval(context)``, raising :class:`NonFiniteInputError` naming the system, the
    port and the time when any entry is not finite."""
    value = port.Eval(context)
    # Σ v is finite if every entry is (NaN and ±inf propagate; a finite sum that overflows,
    # |Σ v| > 1.8e308, goes to the exact re-check): a list and a Python sum cost about a
    # third of a numpy dot, a sixth of np.isfinite(v).all(), and this runs ~13× a tick
    if not math.isfinite(sum(value.tolist())) and not np.isfinite(value).all():
        raise NonFiniteInputError(
            f"{system.get_name() or type(system).__name__}: input port '{port.get_name()}' "
            f"is not finite at t = {context.get_time():.6f} s: {np.asarray(value).tolist()}"
        )
    return value
