"""``RobustAdapter``: the ``robust`` strategy (event-based detection and adaptation) as a
LeafSystem."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem

from drake_admittance.core import robust_adapter as core
from drake_admittance.systems._common import checked


class RobustAdapter(LeafSystem):
    """ψ of eq. (9) against ε, and tank-paid inertia/damping events: the ``robust`` strategy
    (equations and the reason for each mechanism in :mod:`drake_admittance.core.robust_adapter`).

    Detector and adapter in one, like the ``observer`` strategy: it replaces both the
    OscillationDetector and the ParameterAdapter, feeds the admittance and the same EnergyTank,
    and reads the tank's energy. Periodic discrete update every ``h`` (offset 0) calling
    :func:`drake_admittance.core.robust_adapter.robust_step`; every output is a state output,
    so ``index``/``detected`` at tick ``i+1`` describe the inputs of tick ``i`` (as the
    OscillationDetector's) and ``inertia``/``damping`` are ``m_i, d_i``.

    Input ports:
        - ``reference_velocity`` (6): the admittance's ``v_i`` [rad/s, m/s].
        - ``reference_acceleration`` (6): the admittance's ``a_i`` [rad/s², m/s²].
        - ``measured_velocity`` (6): ``ẋ`` at E [rad/s, m/s].
        - ``measured_acceleration`` (6): ``ẍ`` at E [rad/s², m/s²].
        - ``tank_energy`` (1): ``T_i`` [J].
        - ``wrench`` (6): the sensed ``F_i`` [N·m, N] the admittance integrates (limits the
          decay's acceleration; gives the velocity at which the tank books an increase).
        - ``velocity`` (6): the admittance's own ``v_i`` [rad/s, m/s], as the tank books it
          (the same as ``reference_velocity`` unless that is delayed to the measurement's
          instant).
        - ``stopped`` (1, optional): non-zero (the protective stop's code) holds the whole
          state — ``m``, ``d``, the steps, filters and timers — with ``m_{i−1} = m_i``,
          ``index`` 0 and not detected (:func:`drake_admittance.core.hold.robust_hold`);
          unconnected: running.

    Output ports:
        - ``inertia`` (6): ``m_i`` [kg·m², kg].
        - ``damping`` (6): ``d_i = R_d m_i`` [N·m·s/rad, N·s/m].
        - ``index`` (1): ψ (dimensionless).
        - ``detected`` (1): 1.0 when ψ > ε (or, with no step held, the band RMS of ψ's
          components ≥ ``onset_fraction`` · ε) and that band RMS is ≥ ``band_fraction`` · ε
          (ψ carries oscillatory content), else 0.0 (every detection, not only events).
        - ``events`` (1): number of events so far.

    Args:
        params: a :class:`drake_admittance.core.robust_adapter.RobustParams`.
        enabled: when False ``m, d`` stay ``m(0), d(0)`` (``adaptation: false``); ψ, its band
            filter and the ``detected`` flag still run.
    """

    def __init__(self, params: core.RobustParams, enabled: bool = True):
        super().__init__()
        if not isinstance(params, core.RobustParams):
            raise ValueError(f"params: expected core.robust_adapter.RobustParams, got {params!r}")
        self._params = params
        self._enabled = bool(enabled)
        p = params
        self._ref_v = self.DeclareVectorInputPort("reference_velocity", 6)
        self._ref_a = self.DeclareVectorInputPort("reference_acceleration", 6)
        self._meas_v = self.DeclareVectorInputPort("measured_velocity", 6)
        self._meas_a = self.DeclareVectorInputPort("measured_acceleration", 6)
        self._tank = self.DeclareVectorInputPort("tank_energy", 1)
        self._wrench = self.DeclareVectorInputPort("wrench", 6)
        self._velocity = self.DeclareVectorInputPort("velocity", 6)
        self._stopped = self.DeclareVectorInputPort("stopped", 1)
        self._m = self.DeclareDiscreteState(p.m0)
        self._d = self.DeclareDiscreteState(p.d0)
        # [Δm, m_{i−1}, Δm*, α', p, filter1, filter2]: 7 × 6
        self._vec = self.DeclareDiscreteState(np.concatenate([np.zeros(6), p.m0, np.zeros(30)]))
        self._psi = self.DeclareDiscreteState(1)
        self._flag = self.DeclareDiscreteState(1)
        self._events = self.DeclareDiscreteState(1)
        self._since = self.DeclareDiscreteState([float(core.NEVER)])
        # the band's RMS at the last event, each DOF's peak component power since, and the
        # ticks since each DOF was last raised, the step held when the decay began and the
        # slow band power (mechanisms 10, 11), the probe and the decay's smallest slow band
        # power (mechanism 13)
        self._band = self.DeclareDiscreteState(
            np.r_[0.0, np.zeros(6), np.full(6, core.NEVER), np.zeros(12), np.full(6, -1.0),
                  np.zeros(6)]
        )  # fmt: skip
        self.DeclarePeriodicDiscreteUpdateEvent(p.period, 0.0, self._update)
        self._inertia_port = self.DeclareStateOutputPort("inertia", self._m)
        self._damping_port = self.DeclareStateOutputPort("damping", self._d)
        self._index_port = self.DeclareStateOutputPort("index", self._psi)
        self._detected_port = self.DeclareStateOutputPort("detected", self._flag)
        self._events_port = self.DeclareStateOutputPort("events", self._events)

    @property
    def params(self) -> core.RobustParams:
        return self._params

    @property
    def enabled(self) -> bool:
        return self._enabled

    def get_state(self, context) -> core.RobustState:
        """The core state held in ``context``."""
        g = context.get_discrete_state
        v = g(self._vec).value()
        b = g(self._band).value()
        return core.RobustState(
            v[0:6].copy(), g(self._m).value().copy(), g(self._d).value().copy(),
            v[6:12].copy(), v[12:18].copy(), v[18:24].copy(), v[24:30].copy(),
            int(g(self._since).GetAtIndex(0)), float(g(self._psi).GetAtIndex(0)),
            g(self._flag).GetAtIndex(0) > 0.5, int(g(self._events).GetAtIndex(0)),
            v[30:36].copy(), v[36:42].copy(), float(b[0]),
            b[1:7].copy(), b[7:13].copy(), b[13:19].copy(), b[19:25].copy(),
            b[25:31].copy(), b[31:37].copy(),
        )  # fmt: skip

    def _update(self, context, discrete_state):
        stopped = self._stopped
        if stopped.HasValue(context) and stopped.Eval(context)[0] != 0.0:
            self._hold(context, discrete_state)
            return
        nxt = core.robust_step(
            self._params,
            self.get_state(context),
            checked(self, self._ref_v, context),
            checked(self, self._ref_a, context),
            checked(self, self._meas_v, context),
            checked(self, self._meas_a, context),
            float(checked(self, self._tank, context)[0]),
            checked(self, self._wrench, context),
            checked(self, self._velocity, context),
        )
        discrete_state.set_value(self._psi, [nxt.psi])
        discrete_state.set_value(self._flag, [1.0 if nxt.detected else 0.0])
        if not self._enabled:  # the detector's band filter and power run, m and d hold
            v = discrete_state.get_mutable_value(self._vec)
            v[24:30], v[30:36], v[36:42] = nxt.power, nxt.filter1, nxt.filter2
            return
        discrete_state.set_value(
            self._vec,
            np.concatenate(
                [
                    nxt.delta_inertia,
                    nxt.previous_inertia,
                    nxt.target,
                    nxt.weights,
                    nxt.power,
                    nxt.filter1,
                    nxt.filter2,
                ]  # fmt: skip
            ),
        )
        discrete_state.set_value(self._m, nxt.inertia)
        discrete_state.set_value(self._d, nxt.damping)
        discrete_state.set_value(self._since, [float(nxt.since_event)])
        discrete_state.set_value(self._events, [float(nxt.events)])
        discrete_state.set_value(
            self._band,
            np.r_[
                nxt.event_band,
                nxt.peak_power,
                nxt.raised_since,
                nxt.held_step,
                nxt.slow_power,
                nxt.probe,
                nxt.decay_power,
            ],
        )

    def _hold(self, context, discrete_state):
        """A held tick (core.hold.robust_hold): ψ 0, not detected, m_{i−1} = m_i, the rest as
        it is."""
        discrete_state.set_value(self._psi, [0.0])
        discrete_state.set_value(self._flag, [0.0])
        if self._enabled:  # disabled, m_{i−1} stays m(0) = m
            vec = discrete_state.get_mutable_value(self._vec)
            vec[6:12] = context.get_discrete_state(self._m).value()

    def get_reference_velocity_input_port(self):
        return self._ref_v

    def get_reference_acceleration_input_port(self):
        return self._ref_a

    def get_measured_velocity_input_port(self):
        return self._meas_v

    def get_measured_acceleration_input_port(self):
        return self._meas_a

    def get_tank_energy_input_port(self):
        return self._tank

    def get_wrench_input_port(self):
        return self._wrench

    def get_velocity_input_port(self):
        return self._velocity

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

    def get_events_output_port(self):
        return self._events_port
