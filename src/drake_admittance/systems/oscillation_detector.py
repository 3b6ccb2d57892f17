"""``OscillationDetector``: the detection index ψ of eq. (6)–(9) as a Drake LeafSystem."""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from drake_admittance.core import detector as core
from drake_admittance.systems._common import checked


class OscillationDetector(LeafSystem):
    """``ψ = ‖ë + R_d ė‖`` and the flag ``ψ > ε`` (eq. 9), docs/design.md §Detector.

    Periodic discrete update every ``period`` s (offset 0) calling
    :func:`drake_admittance.core.detector.detection_index`; outputs are state outputs, so
    ``index`` and ``detected`` at tick ``i+1`` describe the inputs of tick ``i``.

    Input ports:
        - ``reference_velocity`` (6): ``ẋ̄`` [rad/s, m/s], the admittance's velocity.
        - ``reference_acceleration`` (6): ``ẍ̄`` [rad/s², m/s²].
        - ``measured_velocity`` (6): ``ẋ`` = measured ``V_WE`` [rad/s, m/s].
        - ``measured_acceleration`` (6): ``ẍ`` [rad/s², m/s²].
        - ``stopped`` (1, optional): non-zero (the protective stop's code) holds the
          detector: ``index`` 0, not detected (:mod:`drake_admittance.core.hold`);
          unconnected: running.

    Output ports:
        - ``index`` (1): ψ (dimensionless).
        - ``detected`` (1): 1.0 when ψ > ε, else 0.0.

    Args:
        threshold: ε (dimensionless), > 0.
        velocity_bounds: ``Ẋ`` [rad/s, m/s] (6), > 0.
        acceleration_bounds: ``Ẍ`` [rad/s², m/s²] (6), > 0.
        damping_ratio: diagonal of ``R_d = M(0)⁻¹ D(0)`` [1/s] (6), > 0.
        period: control period ``h`` [s].
        active_dofs: six booleans; inactive DOFs contribute nothing to ψ.
    """

    def __init__(
        self,
        threshold,
        velocity_bounds,
        acceleration_bounds,
        damping_ratio,
        period=1e-3,
        active_dofs=(True,) * 6,
    ):
        super().__init__()
        self._params = core.DetectorParams(
            threshold, velocity_bounds, acceleration_bounds, damping_ratio, period, active_dofs
        )
        self._ref_v = self.DeclareVectorInputPort("reference_velocity", 6)
        self._ref_a = self.DeclareVectorInputPort("reference_acceleration", 6)
        self._meas_v = self.DeclareVectorInputPort("measured_velocity", 6)
        self._meas_a = self.DeclareVectorInputPort("measured_acceleration", 6)
        self._stopped = self.DeclareVectorInputPort("stopped", 1)
        self._psi_index = self.DeclareDiscreteState(1)
        self._flag_index = self.DeclareDiscreteState(1)
        self.DeclarePeriodicDiscreteUpdateEvent(self._params.period, 0.0, self._update)
        self._index_port = self.DeclareStateOutputPort("index", self._psi_index)
        self._detected_port = self.DeclareStateOutputPort("detected", self._flag_index)

    @property
    def params(self) -> core.DetectorParams:
        return self._params

    def _update(self, context, discrete_state):
        stopped = self._stopped
        if stopped.HasValue(context) and stopped.Eval(context)[0] != 0.0:
            discrete_state.set_value(self._psi_index, [0.0])
            discrete_state.set_value(self._flag_index, [0.0])
            return
        psi, detected = core.detection_index(
            self._params,
            checked(self, self._ref_v, context),
            checked(self, self._ref_a, context),
            checked(self, self._meas_v, context),
            checked(self, self._meas_a, context),
        )
        discrete_state.set_value(self._psi_index, [psi])
        discrete_state.set_value(self._flag_index, [1.0 if detected else 0.0])

    def get_reference_velocity_input_port(self):
        return self._ref_v

    def get_reference_acceleration_input_port(self):
        return self._ref_a

    def get_measured_velocity_input_port(self):
        return self._meas_v

    def get_measured_acceleration_input_port(self):
        return self._meas_a

    def get_stopped_input_port(self):
        return self._stopped

    def get_index_output_port(self):
        return self._index_port

    def get_detected_output_port(self):
        return self._detected_port
