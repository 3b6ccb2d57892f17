"""``ParameterAdapter``: the inertia/damping adaptation of eq. (20)–(25) as a LeafSystem."""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from drake_admittance.core import adapter as core
from drake_admittance.systems._common import checked


class ParameterAdapter(LeafSystem):
    """Raise inertia on detection, decay it by ``β``, keep ``D = R_d M`` (eq. 22–25),
    docs/design.md §Adapter.

    Periodic discrete update every ``period`` s (offset 0) calling
    :func:`drake_admittance.core.adapter.adapter_step`; outputs are state outputs.

    **Rule beyond eq. (22)** (see :mod:`drake_admittance.core.adapter` for the proof): the
    increase is paid from ``E_i = T_i − δ − ½ Σ_j max(0, m_{i,j} − m_{i−1,j}) v_{i,j}²``, the
    tank energy left once the previous, not-yet-booked increase is paid, and DOF ``j`` uses the
    velocity bound ``Ẋ_j`` while ``|v_j| ≤ Ẋ_j``, else ``1.2 |v_j|``:
    ``s_j = min(2 α_j E_i⁺ / V_j², m̄_j)``. This is exactly eq. (22) after a quiet period with
    ``|v_j| ≤ Ẋ_j``, and the tank never has a ``deficit`` while ``|F_j| ≤ d_j Ẋ_j``.

    Input ports:
        - ``detected`` (1): the detector's flag (> 0.5 means detected).
        - ``tank_energy`` (1): ``T_i`` [J].
        - ``velocity`` (6): admittance velocity ``v_i`` [rad/s, m/s].
        - ``stopped`` (1, optional): non-zero (the protective stop's code) holds ``Δm``,
          ``m``, ``d`` — no step, no decay — and sets the remembered ``m_{i−1}`` to ``m_i``
          (:func:`drake_admittance.core.hold.adapter_hold`); unconnected: running.

    Output ports:
        - ``inertia`` (6): ``m_i`` [kg·m², kg].
        - ``damping`` (6): ``d_i = R_d m_i`` [N·m·s/rad, N·s/m].

    Args:
        nominal_inertia: ``m(0)`` [kg·m², kg] (6), > 0.
        nominal_damping: ``d(0)`` [N·m·s/rad, N·s/m] (6), > 0.
        weights: ``α`` (6), ≥ 0, summing to 1 (eq. 19).
        velocity_bounds: ``Ẋ`` [rad/s, m/s] (6), > 0.
        max_inertia_step: ``m̄`` [kg·m², kg] (6), > 0 (eq. 21).
        forgetting_factor: ``β ∈ (0, 1]`` per period (eq. 24).
        min_energy: tank floor ``δ`` [J], > 0.
        period: control period ``h`` [s].
        active_dofs: six booleans (beyond the paper's arguments): inactive DOFs never adapt.
        enabled: when False the update holds ``m = m(0), d = d(0)`` (the ``fixed`` strategy
            and ``--no-adaptation``), keeping the same diagram.
    """

    def __init__(
        self,
        nominal_inertia,
        nominal_damping,
        weights,
        velocity_bounds,
        max_inertia_step,
        forgetting_factor,
        min_energy,
        period=1e-3,
        active_dofs=(True,) * 6,
        enabled=True,
    ):
        super().__init__()
        self._params = core.AdapterParams(
            nominal_inertia,
            nominal_damping,
            weights,
            velocity_bounds,
            max_inertia_step,
            forgetting_factor,
            min_energy,
            period,
            active_dofs,
        )
        self._enabled = bool(enabled)
        p = self._params
        self._detected = self.DeclareVectorInputPort("detected", 1)
        self._tank_energy = self.DeclareVectorInputPort("tank_energy", 1)
        self._velocity = self.DeclareVectorInputPort("velocity", 6)
        self._stopped = self.DeclareVectorInputPort("stopped", 1)
        self._m_index = self.DeclareDiscreteState(p.m0)
        self._d_index = self.DeclareDiscreteState(p.d0)
        self._dm_index = self.DeclareDiscreteState(6)
        self._m_prev_index = self.DeclareDiscreteState(p.m0)
        if self._enabled:
            self.DeclarePeriodicDiscreteUpdateEvent(p.period, 0.0, self._update)
        self._inertia_port = self.DeclareStateOutputPort("inertia", self._m_index)
        self._damping_port = self.DeclareStateOutputPort("damping", self._d_index)

    @property
    def params(self) -> core.AdapterParams:
        return self._params

    @property
    def enabled(self) -> bool:
        return self._enabled

    def get_state(self, context) -> core.AdapterState:
        """The core state held in ``context``."""
        g = context.get_discrete_state
        return core.AdapterState(
            g(self._dm_index).value(),
            g(self._m_index).value(),
            g(self._d_index).value(),
            g(self._m_prev_index).value(),
        )

    def _update(self, context, discrete_state):
        stopped = self._stopped
        if stopped.HasValue(context) and stopped.Eval(context)[0] != 0.0:
            # core.hold.adapter_hold: Δm, m, d as they are, m_{i−1} = m_i
            m = context.get_discrete_state(self._m_index).value()
            discrete_state.set_value(self._m_prev_index, m)
            return
        detected = float(checked(self, self._detected, context)[0]) > 0.5
        T = float(checked(self, self._tank_energy, context)[0])
        v = checked(self, self._velocity, context)
        g = context.get_discrete_state
        # the step reads m_{i−1} only on a detection and d_i never (each state access is a
        # pybind call)
        m_prev = g(self._m_prev_index).value() if detected else None
        state = core.AdapterState(g(self._dm_index).value(), g(self._m_index).value(), None,
                                  m_prev)  # fmt: skip
        nxt = core.adapter_step(self._params, state, detected, T, v)
        discrete_state.set_value(self._dm_index, nxt.delta_inertia)
        discrete_state.set_value(self._m_index, nxt.inertia)
        discrete_state.set_value(self._d_index, nxt.damping)
        discrete_state.set_value(self._m_prev_index, nxt.previous_inertia)

    def get_detected_input_port(self):
        return self._detected

    def get_tank_energy_input_port(self):
        return self._tank_energy

    def get_velocity_input_port(self):
        return self._velocity

    def get_stopped_input_port(self):
        return self._stopped

    def get_inertia_output_port(self):
        return self._inertia_port

    def get_damping_output_port(self):
        return self._damping_port
