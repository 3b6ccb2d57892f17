"""``StabilityObserver``: the frequency-domain instability observer as a Drake LeafSystem."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem

from drake_admittance.core import hold
from drake_admittance.core import observer as core
from drake_admittance.systems._common import checked


class StabilityObserver(LeafSystem):
    """Dimeas & Aspragathos (2016) instability index ``I_s`` raising damping: the ``observer``
    strategy (see :mod:`drake_admittance.core.observer` for the equations and sources).

    Detector and adapter in one: it replaces both the OscillationDetector and the
    ParameterAdapter, and its ``inertia``/``damping`` go to the admittance and to the same
    EnergyTank (which books damping power only, since ``m`` stays ``m(0)``). Periodic discrete
    update every ``sample_period`` s (offset 0, a multiple of ``h``) calling
    :func:`drake_admittance.core.observer.observer_step`. All state is discrete state: the ring
    buffer of the last ``N`` forces (``N × k``, k active axes), its head, ``I_s``, the flag and
    ``m, d``. Outputs are state outputs.

    Input ports:
        - ``wrench`` (6): sensed ``F`` [N·m, N].
        - ``stopped`` (1, optional): non-zero (the protective stop's code) holds the
          observer: window, ``m``, ``d`` as they are, ``I_s`` 0 (its memory restarts at the
          resume) and not detected (:func:`drake_admittance.core.hold.observer_hold`);
          unconnected: running.

    Output ports:
        - ``inertia`` (6): ``m = m(0)`` [kg·m², kg].
        - ``damping`` (6): ``d`` [N·m·s/rad, N·s/m].
        - ``index`` (1): ``I_s`` (dimensionless).
        - ``detected`` (1): 1.0 when ``I_s > I_c``, else 0.0.

    Args:
        params: a :class:`drake_admittance.core.observer.ObserverParams`.
        enabled: when False ``d`` stays ``d(0)`` (``adaptation: false``); the index still runs.
    """

    def __init__(self, params: core.ObserverParams, enabled: bool = True):
        super().__init__()
        if not isinstance(params, core.ObserverParams):
            raise ValueError(f"params: expected core.observer.ObserverParams, got {params!r}")
        self._params = params
        self._enabled = bool(enabled)
        p = params
        k = p.active_index.size
        self._wrench = self.DeclareVectorInputPort("wrench", 6)
        self._stopped = self.DeclareVectorInputPort("stopped", 1)
        self._buffer_index = self.DeclareDiscreteState(p.window * k)
        # scalars = [head, I_s, detected]
        self._scalars_index = self.DeclareDiscreteState(3)
        self._m_index = self.DeclareDiscreteState(np.array(p.nominal_inertia))
        self._d_index = self.DeclareDiscreteState(np.array(p.nominal_damping))
        self.DeclarePeriodicDiscreteUpdateEvent(p.sample_period, 0.0, self._update)
        self._inertia_port = self.DeclareStateOutputPort("inertia", self._m_index)
        self._damping_port = self.DeclareStateOutputPort("damping", self._d_index)
        s = self._scalars_index
        self._index_port = self.DeclareVectorOutputPort(
            "index", 1, self._calc_index, prerequisites_of_calc={self.discrete_state_ticket(s)}
        )
        self._detected_port = self.DeclareVectorOutputPort(
            "detected",
            1,
            self._calc_detected,
            prerequisites_of_calc={self.discrete_state_ticket(s)},
        )

    @property
    def params(self) -> core.ObserverParams:
        return self._params

    def get_state(self, context) -> core.ObserverState:
        """The core state held in ``context``."""
        p = self._params
        buf = context.get_discrete_state(self._buffer_index).value()
        sc = context.get_discrete_state(self._scalars_index).value()
        return core.ObserverState(
            buf.reshape(p.window, p.active_index.size), int(round(sc[0])), float(sc[1])
        )

    def _update(self, context, discrete_state):
        stopped = self._stopped
        if stopped.HasValue(context) and stopped.Eval(context)[0] != 0.0:
            held = hold.observer_hold(self.get_state(context))
            discrete_state.set_value(self._scalars_index, [float(held.head), held.index, 0.0])
            return
        F = checked(self, self._wrench, context)
        nxt, m, d, detected = core.observer_step(self._params, self.get_state(context), F)
        discrete_state.set_value(self._buffer_index, nxt.buffer.reshape(-1))
        discrete_state.set_value(
            self._scalars_index, [float(nxt.head), nxt.index, 1.0 if detected else 0.0]
        )
        if self._enabled:
            discrete_state.set_value(self._m_index, m)
            discrete_state.set_value(self._d_index, d)

    def _calc_index(self, context, output):
        output.SetAtIndex(0, context.get_discrete_state(self._scalars_index).GetAtIndex(1))

    def _calc_detected(self, context, output):
        output.SetAtIndex(0, context.get_discrete_state(self._scalars_index).GetAtIndex(2))

    def get_wrench_input_port(self):
        return self._wrench

    def get_stopped_input_port(self):
        return self._stopped

    def get_inertia_output_port(self):
        return self._inertia_port

    def get_damping_output_port(self):
        return self._damping_port

    def get_index_output_port(self):
        return self._index_port

    def get_detected_output_port(self):
        return self._detected_port
