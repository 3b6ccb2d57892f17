"""A frequency-domain instability observer that raises damping (the ``observer`` strategy).

After Dimeas & Aspragathos, "Online stability in human-robot cooperation with admittance
control", IEEE Trans. Haptics 9(2), 2016, as implemented in the fzi ``cartesian_controllers``
``stability_observer.py`` (defaults: 128-sample window at 500 Hz, crossover 20 Hz, 25-sample
RMS over 100 N, decay 0.99). Every observer sample (period ``T_o = 1/sample_rate``)::

    buffer ← the last ``N`` sensed forces F (active DOFs)         (ring buffer, zeros at start)
    |X_k|  = |rfft(buffer)| along time, per axis                   (bins k, 1/(N T_o) Hz apart)
    I_ω    = Σ_{f_k > f_c} |X_k| / Σ_k |X_k|                       (high-band share, 0 if F ≡ 0)
    I_frms = RMS over the last ``n_rms`` samples of ‖F‖ / F_s
    I_s    ← I_ω · I_frms + λ · I_s
    d      = d(0) ⊙ min(1 + g · max(0, I_s − I_c), d̄)             (active DOFs; others d(0))
    m      = m(0)

Differences from the fzi script, on purpose: it applies a 2-D FFT to the N×6 window, mixing the
axes; here each axis gets its own 1-D FFT along time and the magnitudes are summed over the
active axes. Dimeas raises the damping once the index is above a critical value; here the
raise is proportional to the excess over ``I_c`` (``threshold``) and bounded by ``d̄``
(``max_damping_factor``). ``|X|`` is invariant to a circular shift, so the ring buffer needs no
reordering for the FFT. Like the source, the window is rectangular: a large *slow* force
(a few N changing over the 256 ms window) leaks into the high band, so ``I_s`` also grows with
the force level, not only with oscillation (``tests/test_strategies.py`` shows where).
Damping increases dissipate energy: with constant ``m`` the strategy is
passive and the energy tank books no extraction for it.

Units: forces N (N·m), ``T_o`` s, frequencies Hz; ``I_ω, I_frms, I_s`` dimensionless.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from drake_admittance.core import _validate


@dataclass(frozen=True)
class ObserverParams:
    """Constant parameters of the observer.

    Attributes:
        nominal_inertia: ``m(0)`` [kg·m², kg] (6,), > 0.
        nominal_damping: ``d(0)`` [N·m·s/rad, N·s/m] (6,), > 0.
        sample_period: ``T_o`` [s], > 0.
        window: ``N`` samples in the FFT window, ≥ 8.
        crossover_frequency: ``f_c`` [Hz], in ``(0, 1/(2 T_o))``.
        rms_samples: ``n_rms`` in ``[1, N]``.
        force_scale: ``F_s`` [N], > 0.
        decay: ``λ`` in ``[0, 1)`` per observer sample.
        damping_gain: ``g`` > 0.
        max_damping_factor: ``d̄`` ≥ 1.
        threshold: ``I_c`` > 0; ``detected`` is ``I_s > I_c``.
        active_dofs: six booleans; only active axes enter the index and get more damping.
    """

    nominal_inertia: tuple
    nominal_damping: tuple
    sample_period: float = 2e-3
    window: int = 128
    crossover_frequency: float = 20.0
    rms_samples: int = 25
    force_scale: float = 100.0
    decay: float = 0.99
    damping_gain: float = 1.0
    max_damping_factor: float = 10.0
    threshold: float = 0.5
    active_dofs: tuple = (True,) * 6
    high_band: np.ndarray = field(init=False, repr=False, compare=False)
    active_index: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        s = object.__setattr__
        s(self, "nominal_inertia", _validate.vector6("nominal_inertia", self.nominal_inertia))
        s(self, "nominal_damping", _validate.vector6("nominal_damping", self.nominal_damping))
        for name in (
            "sample_period",
            "crossover_frequency",
            "force_scale",
            "damping_gain",
            "threshold",
        ):
            s(self, name, _validate.scalar(name, getattr(self, name)))
        s(self, "decay", _validate.scalar("decay", self.decay, allow_zero=True))
        if self.decay >= 1:
            raise ValueError(f"decay: must lie in [0, 1), got {self.decay}")
        s(
            self,
            "max_damping_factor",
            _validate.scalar("max_damping_factor", self.max_damping_factor),
        )
        if self.max_damping_factor < 1:
            raise ValueError(f"max_damping_factor: must be ≥ 1, got {self.max_damping_factor}")
        if int(self.window) != self.window or self.window < 8:
            raise ValueError(f"window: must be an integer ≥ 8, got {self.window!r}")
        s(self, "window", int(self.window))
        if int(self.rms_samples) != self.rms_samples or not 1 <= self.rms_samples <= self.window:
            raise ValueError(
                f"rms_samples: must be an integer in [1, window], got {self.rms_samples!r}"
            )
        s(self, "rms_samples", int(self.rms_samples))
        nyquist = 0.5 / self.sample_period
        if self.crossover_frequency >= nyquist:
            raise ValueError(
                f"crossover_frequency: must be below the Nyquist frequency {nyquist} Hz, "
                f"got {self.crossover_frequency}"
            )
        s(self, "active_dofs", _validate.bools6("active_dofs", self.active_dofs))
        high = np.fft.rfftfreq(self.window, self.sample_period) > self.crossover_frequency
        active = np.flatnonzero(self.active_dofs)
        for a in (high, active):
            a.setflags(write=False)
        s(self, "high_band", high)
        s(self, "active_index", active)


class ObserverState(NamedTuple):
    """buffer: the last ``N`` forces of the active axes, ring order (N, k) [N];
    head: the row the next sample goes to; index: ``I_s``."""

    buffer: np.ndarray
    head: int
    index: float


def observer_initial_state(params: ObserverParams) -> ObserverState:
    """An all-zero window, ``I_s = 0``."""
    return ObserverState(np.zeros((params.window, params.active_index.size)), 0, 0.0)


def instability_terms(params: ObserverParams, buffer: np.ndarray, head: int) -> tuple[float, float]:
    """``(I_ω, I_frms)`` of a ring ``buffer`` whose newest sample is row ``head − 1``."""
    mag = np.abs(np.fft.rfft(buffer, axis=0))
    total = float(mag.sum())
    i_omega = float(mag[params.high_band].sum()) / total if total > 0 else 0.0
    n = params.rms_samples
    rows = (head - 1 - np.arange(n)) % params.window
    recent = buffer[rows]
    i_frms = float(np.sqrt(np.mean(np.sum(recent * recent, axis=1)))) / params.force_scale
    return i_omega, i_frms


def observer_damping(params: ObserverParams, index: float) -> np.ndarray:
    """``d = d(0) ⊙ min(1 + g max(0, I_s − I_c), d̄)`` on the active DOFs (6,)."""
    factor = min(
        1.0 + params.damping_gain * max(0.0, index - params.threshold), params.max_damping_factor
    )
    d = np.array(params.nominal_damping)
    d[params.active_index] *= factor
    return d


def observer_step(
    params: ObserverParams, state: ObserverState, wrench: np.ndarray
) -> tuple[ObserverState, np.ndarray, np.ndarray, bool]:
    """One observer sample.

    Args:
        params: constants.
        state: the state before the sample.
        wrench: sensed ``F`` [N·m, N] (6,).

    Returns:
        ``(next_state, inertia, damping, detected)``: ``m = m(0)`` and ``d`` (6,) for the
        next period, and ``I_s > I_c``.
    """
    buffer = state.buffer.copy()
    buffer[state.head] = np.asarray(wrench, dtype=float)[params.active_index]
    head = (state.head + 1) % params.window
    i_omega, i_frms = instability_terms(params, buffer, head)
    index = i_omega * i_frms + params.decay * state.index
    damping = observer_damping(params, index)
    inertia = np.array(params.nominal_inertia)
    return ObserverState(buffer, head, index), inertia, damping, index > params.threshold
