"""Fault injection for the F/T sensor model (pure numpy, no pydrake).

A schedule of fault events (``scenario.FaultEvent``: ``kind`` spike | nan | frozen | bias,
``start`` [s], ``duration`` [s], ``magnitude`` [N or N·m], ``direction`` 6-vector) is turned
into tick ranges once (:class:`SensorFaultParams`), and :func:`inject` applies the events
active at control tick ``n`` (time ``t_n = n h``) to one wrench sample ``F_n`` (6,
``[τx, τy, τz, fx, fy, fz]`` in W [N·m, N]):

- ``spike`` and ``bias``: ``F_n + magnitude · direction`` (a spike is meant to be short,
  a single tick when ``duration ≤ h``; a bias is a step that lasts ``duration``);
- ``frozen``: the sample of the event's first tick is repeated (``held``, kept by the caller
  in its state) — a sensor whose driver keeps re-sending its last packet;
- ``nan``: every component NaN (a dropped/corrupt packet decoded as NaN).

Event ``k`` covers the ticks ``n₀ ≤ n < n₀ + max(1, round(duration / h))`` with
``n₀ = round(start / h)``: comparisons are on integer ticks, never on float times.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from drake_admittance.core import _validate as v

#: Fault kinds, in the order of their integer codes in :class:`SensorFaultParams`.
KINDS = ("spike", "nan", "frozen", "bias")


@dataclasses.dataclass(frozen=True)
class SensorFaultParams:
    """Validated fault schedule on the tick grid.

    Attributes:
        period: ``h`` [s].
        kinds: per event, index into :data:`KINDS`.
        first: per event, first tick ``n₀``.
        ticks: per event, number of ticks (≥ 1).
        offsets: per event, ``magnitude · direction`` (6) [N·m, N].
    """

    period: float
    kinds: tuple
    first: tuple
    ticks: tuple
    offsets: tuple

    @staticmethod
    def from_events(events, period: float) -> SensorFaultParams:
        """From objects with ``kind, start, duration, magnitude, direction`` (the scenario's
        ``FaultEvent`` s). Raises ``ValueError`` naming the event and the field."""
        h = v.scalar("period", period)
        kinds, first, ticks, offsets = [], [], [], []
        for k, e in enumerate(events):
            name = f"events[{k}]"
            if e.kind not in KINDS:
                raise ValueError(f"{name}.kind: must be one of {KINDS}, got {e.kind!r}")
            start = v.scalar(f"{name}.start", e.start, allow_zero=True)
            duration = v.scalar(f"{name}.duration", e.duration, allow_zero=True)
            magnitude = v.scalar(f"{name}.magnitude", e.magnitude, positive=False)
            direction = v.vector6(f"{name}.direction", e.direction, positive=False)
            kinds.append(KINDS.index(e.kind))
            first.append(round(start / h))
            ticks.append(max(1, round(duration / h)))
            offsets.append(tuple(magnitude * d for d in direction))
        return SensorFaultParams(h, tuple(kinds), tuple(first), tuple(ticks), tuple(offsets))

    @property
    def empty(self) -> bool:
        return not self.kinds


def tick_of(params: SensorFaultParams, t: float) -> int:
    """The control tick ``n`` of time ``t`` [s] (nearest)."""
    return round(t / params.period)


def active(params: SensorFaultParams, n: int) -> list[int]:
    """Indices of the events active at tick ``n``."""
    return [
        k
        for k, (n0, m) in enumerate(zip(params.first, params.ticks, strict=True))
        if n0 <= n < n0 + m
    ]


def frozen_active(params: SensorFaultParams, n: int) -> bool:
    """Whether a ``frozen`` event covers tick ``n``."""
    frozen = KINDS.index("frozen")
    return any(params.kinds[k] == frozen for k in active(params, n))


def inject(params: SensorFaultParams, n: int, wrench, held=None) -> np.ndarray:
    """The faulty sample at tick ``n`` for the healthy sample ``wrench`` (6) [N·m, N].

    Args:
        params: the schedule.
        n: control tick.
        wrench: healthy sample ``F_n``.
        held: the sample a ``frozen`` event repeats (the caller latches it at the event's
            first tick); None: ``wrench`` itself (the first tick of the freeze).

    Order: frozen replaces the sample, then spikes/biases add, then ``nan`` overrides all.
    """
    F = np.array(wrench, dtype=float).reshape(6)
    on = active(params, n)
    if not on:
        return F
    kinds = [KINDS[params.kinds[k]] for k in on]
    if "frozen" in kinds and held is not None:
        F = np.array(held, dtype=float).reshape(6)
    for k in on:
        if KINDS[params.kinds[k]] in ("spike", "bias"):
            F = F + np.asarray(params.offsets[k])
    if "nan" in kinds:
        F = np.full(6, np.nan)
    return F


__all__ = ["KINDS", "SensorFaultParams", "active", "frozen_active", "inject", "tick_of"]
