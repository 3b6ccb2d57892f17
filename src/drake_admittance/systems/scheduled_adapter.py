"""``ScheduledAdapter`` and ``ProbedPose``: the ``scheduled`` strategy as LeafSystems."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem

from drake_admittance.core import scheduled as core
from drake_admittance.core.admittance import rotation_exp
from drake_admittance.systems._common import checked


class ScheduledAdapter(LeafSystem):
    """The arm's stiffness estimated online, and the inertia it needs, paid from the tank
    (equations in :mod:`drake_admittance.core.scheduled`). Detector and adapter in one, like
    the ``robust`` strategy's ``RobustAdapter``: it feeds the admittance and the same
    EnergyTank and reads the tank's energy. Periodic discrete update every ``h`` (offset 0)
    calling :func:`drake_admittance.core.scheduled.scheduled_step`; every output is a state
    output.

    Input ports:
        - ``reference_velocity`` (6), ``reference_acceleration`` (6): the admittance's
          ``v_i, a_i`` [rad/s, m/s; rad/s², m/s²] (ψ).
        - ``measured_velocity`` (6), ``measured_acceleration`` (6): ``ẋ, ẍ`` at E.
        - ``tank_energy`` (1): ``T_i`` [J].
        - ``wrench`` (6): the sensed ``F_i`` [N·m, N] the admittance integrates.
        - ``velocity`` (6): the admittance's own ``v_i``, as the tank books it.
        - ``stopped`` (1, optional): non-zero (the protective stop's code) holds ``m``,
          ``d`` and the estimate, with ``m_{i−1} = m_i``, ``index`` 0 and not detected;
          unconnected: running.

    Output ports:
        - ``inertia`` (6): ``m_i`` [kg·m², kg]; ``damping`` (6): ``d_i = R_d m_i``.
        - ``index`` (1): ψ; ``detected`` (1): 1.0 when ψ > ε (the paper's detector).
        - ``arm_stiffness`` (6): ``K̂_i`` [N·m/rad, N/m] (0 on inactive DOFs).
        - ``arm_damping`` (6): ``D̂_i`` [N·m·s/rad, N·s/m].
        - ``stiffness_confidence`` (6): the share of the band force the fit explains [-].
        - ``probe`` (6): the probe for the reference pose at ``t_i``, ``[θ rad, p m]``.

    Args:
        params: a :class:`drake_admittance.core.scheduled.ScheduledParams`.
        enabled: when False ``m, d`` stay ``m(0), d(0)`` (``adaptation: false``); ψ, the
            estimate and the probe still run (a calibration run sees the probe it tunes for).
    """

    def __init__(self, params: core.ScheduledParams, enabled: bool = True):
        super().__init__()
        if not isinstance(params, core.ScheduledParams):
            raise ValueError(f"params: expected core.scheduled.ScheduledParams, got {params!r}")
        self._params = params
        self._enabled = bool(enabled)
        p = params
        port = self.DeclareVectorInputPort
        self._ref_v = port("reference_velocity", 6)
        self._ref_a = port("reference_acceleration", 6)
        self._meas_v = port("measured_velocity", 6)
        self._meas_a = port("measured_acceleration", 6)
        self._tank = port("tank_energy", 1)
        self._wrench = port("wrench", 6)
        self._velocity = port("velocity", 6)
        self._stopped = port("stopped", 1)
        state = self.DeclareDiscreteState
        self._m = state(p.m0)
        self._d = state(p.d0)
        # [Δm, m_{i−1}, D̂, confidence, m*] (5 × 6), the estimator, its delay line
        self._vec = state(np.concatenate([np.zeros(6), p.m0, np.zeros(12), p.m0]))
        self._K = state(6)
        self._psi = state(1)
        self._flag = state(1)
        self._probe = state(core.probe_offset(p, 0.0))
        self._est = state(np.zeros(core._EST_ROWS * 6))
        self._delay = state(max(6 * core._DELAY_ROWS * p.sensor_delay_ticks, 1))
        self.DeclarePeriodicDiscreteUpdateEvent(p.period, 0.0, self._update)
        out = self.DeclareStateOutputPort
        self._inertia_port = out("inertia", self._m)
        self._damping_port = out("damping", self._d)
        self._index_port = out("index", self._psi)
        self._detected_port = out("detected", self._flag)
        self._stiffness_port = out("arm_stiffness", self._K)
        self._probe_port = out("probe", self._probe)
        self.DeclareVectorOutputPort(
            "arm_damping", 6, lambda c, o: o.SetFromVector(c.get_discrete_state(self._vec)
                                                           .value()[12:18]),
            prerequisites_of_calc={self.discrete_state_ticket(self._vec)},
        )  # fmt: skip
        self.DeclareVectorOutputPort(
            "stiffness_confidence", 6, lambda c, o: o.SetFromVector(
                c.get_discrete_state(self._vec).value()[18:24]),
            prerequisites_of_calc={self.discrete_state_ticket(self._vec)},
        )  # fmt: skip

    @property
    def params(self) -> core.ScheduledParams:
        return self._params

    @property
    def enabled(self) -> bool:
        return self._enabled

    def get_state(self, context) -> core.ScheduledState:
        """The core state held in ``context``."""
        g = context.get_discrete_state
        v = g(self._vec).value()
        n = self._params.sensor_delay_ticks
        return core.ScheduledState(
            v[0:6].copy(), g(self._m).value().copy(), g(self._d).value().copy(),
            v[6:12].copy(), g(self._K).value().copy(), v[12:18].copy(), v[18:24].copy(),
            v[24:30].copy(), float(g(self._psi).GetAtIndex(0)),
            g(self._flag).GetAtIndex(0) > 0.5,
            g(self._est).value().reshape(core._EST_ROWS, 6).copy(),
            g(self._delay).value()[: 6 * core._DELAY_ROWS * n].reshape(core._DELAY_ROWS * n, 6)
            .copy(),
        )  # fmt: skip

    def _update(self, context, discrete_state):
        stopped = self._stopped
        if stopped.HasValue(context) and stopped.Eval(context)[0] != 0.0:
            # held with the arm: nothing moves, nothing is detected, the last increase
            # (never booked: the velocity it would act on is gone) is not subtracted again
            discrete_state.set_value(self._psi, [0.0])
            discrete_state.set_value(self._flag, [0.0])
            vec = discrete_state.get_mutable_value(self._vec)
            vec[6:12] = context.get_discrete_state(self._m).value()
            return
        nxt = core.scheduled_step(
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
        t_next = context.get_time() + self._params.period
        discrete_state.set_value(self._psi, [nxt.psi])
        discrete_state.set_value(self._flag, [1.0 if nxt.detected else 0.0])
        discrete_state.set_value(self._K, nxt.stiffness)
        discrete_state.set_value(self._probe, core.probe_offset(self._params, t_next))
        discrete_state.set_value(self._est, nxt.estimator.reshape(-1))
        if nxt.delay.size:
            discrete_state.set_value(self._delay, nxt.delay.reshape(-1))
        vec = discrete_state.get_mutable_value(self._vec)
        vec[12:18], vec[18:24], vec[24:30] = nxt.arm_damping, nxt.confidence, nxt.target
        if not self._enabled:
            return
        vec[0:6], vec[6:12] = nxt.delta_inertia, nxt.previous_inertia
        discrete_state.set_value(self._m, nxt.inertia)
        discrete_state.set_value(self._d, nxt.damping)

    def get_inertia_output_port(self):
        return self._inertia_port

    def get_damping_output_port(self):
        return self._damping_port

    def get_index_output_port(self):
        return self._index_port

    def get_detected_output_port(self):
        return self._detected_port

    def get_arm_stiffness_output_port(self):
        return self._stiffness_port

    def get_probe_output_port(self):
        return self._probe_port


class ProbedPose(LeafSystem):
    """The admittance's reference pose with the probe added: ``p + p_probe``,
    ``R = exp([θ_probe]×) R_ref``, for the differential IK.

    Input ports:
        - ``pose`` (12): ``[p_WE (3) [m], R_WE row by row (9)]`` (the admittance's
          ``pose_vector``).
        - ``probe`` (6): ``[θ (3) rad, p (3) m]`` (``ScheduledAdapter``'s ``probe``).

    Output ports:
        - ``pose`` (12): the probed pose, same layout (narrow prerequisites: its two inputs).
    """

    def __init__(self):
        super().__init__()
        self._pose = self.DeclareVectorInputPort("pose", 12)
        self._probe = self.DeclareVectorInputPort("probe", 6)
        self._out = self.DeclareVectorOutputPort(
            "pose", 12, self._calc,
            prerequisites_of_calc={self._pose.ticket(), self._probe.ticket()},
        )  # fmt: skip

    def _calc(self, context, output):
        pose = self._pose.Eval(context)
        probe = self._probe.Eval(context)
        out = pose.copy()
        out[:3] += probe[3:]
        if probe[0] or probe[1] or probe[2]:
            out[3:] = (rotation_exp(probe[:3]) @ pose[3:].reshape(3, 3)).reshape(9)
        output.SetFromVector(out)

    def get_pose_input_port(self):
        return self._pose

    def get_probe_input_port(self):
        return self._probe

    def get_pose_output_port(self):
        return self._out
