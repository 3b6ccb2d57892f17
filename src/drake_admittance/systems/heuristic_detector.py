"""``HeuristicDetector``: the earlier detection rule of eq. (5) as a Drake LeafSystem."""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from drake_admittance.core import heuristic as core
from drake_admittance.systems._common import checked


class HeuristicDetector(LeafSystem):
    """``‖F − M ẍ − D ẋ‖ > ε`` (eq. 5, ref. [8]): the ``heuristic`` strategy's detector.

    Same outputs as :class:`~drake_admittance.systems.OscillationDetector`, so it feeds the
    same :class:`~drake_admittance.systems.ParameterAdapter`. Periodic discrete update every
    ``period`` s (offset 0) calling :func:`drake_admittance.core.heuristic.model_residual`;
    outputs are state outputs (no direct feedthrough, so reading the adapter's ``inertia`` and
    ``damping`` makes no algebraic loop).

    Input ports:
        - ``wrench`` (6): sensed ``F`` [N·m, N], the admittance's input.
        - ``inertia`` (6): current ``m`` [kg·m², kg].
        - ``damping`` (6): current ``d`` [N·m·s/rad, N·s/m].
        - ``measured_velocity`` (6): the robot's ``ẋ`` = measured ``V_WE`` [rad/s, m/s].
        - ``measured_acceleration`` (6): the robot's ``ẍ`` [rad/s², m/s²].
        - ``stopped`` (1, optional): non-zero (the protective stop's code) holds the
          detector: ``index`` 0, not detected (:mod:`drake_admittance.core.hold`);
          unconnected: running.

    Output ports:
        - ``index`` (1): ``‖F − M ẍ − D ẋ‖₂`` over the active DOFs [N (N·m)].
        - ``detected`` (1): 1.0 when the index exceeds ``ε``, else 0.0.

    Args:
        threshold: ``ε`` [N (N·m)], > 0.
        period: control period ``h`` [s].
        active_dofs: six booleans; inactive DOFs contribute nothing to the index.
    """

    def __init__(self, threshold, period=1e-3, active_dofs=(True,) * 6):
        super().__init__()
        self._params = core.HeuristicParams(threshold, active_dofs)
        self._period = float(period)
        self._wrench = self.DeclareVectorInputPort("wrench", 6)
        self._inertia = self.DeclareVectorInputPort("inertia", 6)
        self._damping = self.DeclareVectorInputPort("damping", 6)
        self._meas_v = self.DeclareVectorInputPort("measured_velocity", 6)
        self._meas_a = self.DeclareVectorInputPort("measured_acceleration", 6)
        self._stopped = self.DeclareVectorInputPort("stopped", 1)
        self._index_index = self.DeclareDiscreteState(1)
        self._flag_index = self.DeclareDiscreteState(1)
        self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)
        self._index_port = self.DeclareStateOutputPort("index", self._index_index)
        self._detected_port = self.DeclareStateOutputPort("detected", self._flag_index)

    @property
    def params(self) -> core.HeuristicParams:
        return self._params

    def _update(self, context, discrete_state):
        stopped = self._stopped
        if stopped.HasValue(context) and stopped.Eval(context)[0] != 0.0:
            discrete_state.set_value(self._index_index, [0.0])
            discrete_state.set_value(self._flag_index, [0.0])
            return
        index, detected = core.model_residual(
            self._params,
            checked(self, self._wrench, context),
            checked(self, self._inertia, context),
            checked(self, self._damping, context),
            checked(self, self._meas_v, context),
            checked(self, self._meas_a, context),
        )
        discrete_state.set_value(self._index_index, [index])
        discrete_state.set_value(self._flag_index, [1.0 if detected else 0.0])

    def get_wrench_input_port(self):
        return self._wrench

    def get_inertia_input_port(self):
        return self._inertia

    def get_damping_input_port(self):
        return self._damping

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
