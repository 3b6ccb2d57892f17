"""The wrench guard: what the controller does with a faulty F/T sample (pure numpy).

Between the F/T sensor and the admittance's ``wrench`` input. Per control tick, for the
sensed sample ``F_n`` (6, ``[τx, τy, τz, fx, fy, fz]`` in W [N·m, N]) it returns the wrench
the admittance (and the passivity monitor) gets and a fault code:

====  ============  =========================================================================
code  name          policy
====  ============  =========================================================================
0     ``OK``        ``F_n`` passes unchanged.
1     ``SATURATED`` some ``|F_n,i| > limit_i``: that component is clipped to ``±limit_i``
                    (a spike's energy is bounded; the sample is otherwise believed).
2     ``NON_FINITE`` a NaN/inf component: the whole wrench is **zero** (nothing about the
                    sample can be trusted, and a held stale value would keep pushing).
3     ``FROZEN``    ``F_n`` bit-identical to ``F_{n−1}`` for ``frozen_ticks`` consecutive
                    samples (sensor noise makes a live signal differ every sample): zero.
====  ============  =========================================================================

After a code-2/3 fault the code stays raised for ``recovery_ticks`` consecutive good
samples, over which the (clipped) wrench fades back in linearly, ``F · k / (recovery_ticks +
1)`` for the ``k``-th good sample; then it passes unscaled and the code drops to 0. The fade
keeps the hand's force — which built up while the reference stood still — from hitting the
admittance as a step (a jolt, and a spurious oscillation detection); any new bad sample
zeroes it again at once. With a zero wrench the admittance
``M v̇ + D v = 0`` brings the reference to rest with the time constant ``m_i / d_i``
(0.1 s at ``m(0) = 0.5`` kg, ``d(0) = 5`` N·s/m; the adapter keeps ``d/m`` when it raises
``m``): a safe stop of the reference without a new port on the admittance.

What the guard cannot do: tell a **bias step** (an offset appearing in the sensor) from a
real push. A bias within the limits passes; the tank and the passivity check still hold,
because the monitor sees exactly the guarded wrench the admittance integrates, and
passivity holds for any input wrench.

State ``(previous, repeats, latched, good)``: last finite sample (6), consecutive repeats of
it, the latched fault code (0, 2 or 3), good samples since the latched fault ended.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np

from drake_admittance.core import _validate as v

OK, SATURATED, NON_FINITE, FROZEN = 0, 1, 2, 3
FAULT_NAMES = {OK: "ok", SATURATED: "saturated", NON_FINITE: "non_finite", FROZEN: "frozen"}


@dataclasses.dataclass(frozen=True)
class WrenchGuardParams:
    """Attributes:
    limit: saturation bound per component (6) [N·m, N], positive.
    frozen_ticks: consecutive bit-identical repeats that mean "frozen" (0 = no check).
    recovery_ticks: good samples after a non-finite/frozen fault over which the wrench fades
        back in (0: passes at once).
    """

    limit: tuple
    frozen_ticks: int = 20
    recovery_ticks: int = 100

    _upper: np.ndarray = dataclasses.field(init=False, repr=False, compare=False)
    _lower: np.ndarray = dataclasses.field(init=False, repr=False, compare=False)
    _upper_list: tuple = dataclasses.field(init=False, repr=False, compare=False)
    _lower_list: tuple = dataclasses.field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "limit", v.vector6("limit", self.limit))
        upper = np.array(self.limit)
        lower = -upper
        upper.setflags(write=False)
        lower.setflags(write=False)
        object.__setattr__(self, "_upper", upper)
        object.__setattr__(self, "_lower", lower)
        object.__setattr__(self, "_upper_list", tuple(upper.tolist()))  # as floats
        object.__setattr__(self, "_lower_list", tuple(lower.tolist()))
        for name in ("frozen_ticks", "recovery_ticks"):
            n = getattr(self, name)
            if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 0:
                raise ValueError(f"{name}: must be an integer ≥ 0, got {n!r}")
            object.__setattr__(self, name, int(n))


class WrenchGuardState(NamedTuple):
    previous: np.ndarray  # last finite sample (6) [N·m, N]
    repeats: int  # consecutive samples equal to their predecessor
    latched: int  # latched fault code: OK, NON_FINITE or FROZEN
    good: int  # good samples since the latched fault's cause went away


def guard_initial_state() -> WrenchGuardState:
    return WrenchGuardState(np.zeros(6), 0, OK, 0)


def state_to_vector(s: WrenchGuardState, out: np.ndarray | None = None) -> np.ndarray:
    """``[previous (6), repeats, latched, good]`` (9) for a Drake discrete state (written
    into ``out`` when given)."""
    x = np.empty(9) if out is None else out
    x[:6] = s.previous
    x[6], x[7], x[8] = s.repeats, s.latched, s.good
    return x


def state_from_vector(x, copy: bool = True) -> WrenchGuardState:
    """The state held in ``x`` (9); ``copy=False`` keeps a view of ``x[:6]`` (for a caller
    that is done with the state before ``x`` changes)."""
    x = np.asarray(x, dtype=float)
    repeats, latched, good = x[6:9].tolist()
    return WrenchGuardState(x[:6].copy() if copy else x[:6], int(repeats), int(latched), int(good))


def guard_step(params: WrenchGuardParams, state: WrenchGuardState, sample):
    """One tick: ``(wrench (6), code, next_state)`` for the sensed ``sample`` (6)."""
    F = np.asarray(sample, dtype=float).reshape(6)
    Fs = F.tolist()
    # Σ F is finite if every entry is (NaN and ±inf propagate; a finite sum that overflows
    # goes to the exact check): far cheaper than np.isfinite(F).all() on the healthy path
    if not math.isfinite(sum(Fs)) and not np.isfinite(F).all():
        return np.zeros(6), NON_FINITE, WrenchGuardState(state.previous, 0, NON_FINITE, 0)
    # the tests on Python floats (F is finite here): a numpy reduction (.all()) costs
    # several elementwise operations on 6 numbers; the comparisons are the same
    repeats = state.repeats + 1 if Fs == state.previous.tolist() else 0
    if params.frozen_ticks > 0 and repeats >= params.frozen_ticks:
        return np.zeros(6), FROZEN, WrenchGuardState(F, repeats, FROZEN, 0)
    inside = all(map(float.__le__, Fs, params._upper_list)) and all(
        map(float.__ge__, Fs, params._lower_list)
    )
    out = F.copy() if inside else np.minimum(np.maximum(F, params._lower), params._upper)
    if state.latched != OK:
        good = state.good + 1
        if good <= params.recovery_ticks:
            scale = good / (params.recovery_ticks + 1)
            return scale * out, state.latched, WrenchGuardState(F, repeats, state.latched, good)
    return out, OK if inside else SATURATED, WrenchGuardState(F, repeats, OK, 0)


__all__ = [
    "FAULT_NAMES",
    "FROZEN",
    "NON_FINITE",
    "OK",
    "SATURATED",
    "WrenchGuardParams",
    "WrenchGuardState",
    "guard_initial_state",
    "guard_step",
    "state_from_vector",
    "state_to_vector",
]
