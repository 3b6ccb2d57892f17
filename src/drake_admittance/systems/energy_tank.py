"""``EnergyTank``: the energy tank of eq. (12)–(16) as a Drake LeafSystem."""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from drake_admittance.core import tank as core
from drake_admittance.systems._common import checked


class EnergyTank(LeafSystem):
    """Energy tank ``T = ½ z²`` fed by damping and paying for inertia increases, docs/design.md
    §Tank.

    Periodic discrete update every ``period`` s (offset 0) calling
    :func:`drake_admittance.core.tank.tank_step`; outputs are state outputs.

    Input ports:
        - ``velocity`` (6): admittance velocity ``v_i`` [rad/s, m/s].
        - ``inertia`` (6): ``m_i`` [kg·m², kg].
        - ``damping`` (6): ``d_i`` [N·m·s/rad, N·s/m].

    Output ports:
        - ``energy`` (1): ``T_i`` [J].
        - ``deficit`` (1): cumulative energy the floor ``δ`` had to cover [J]; 0 in a correct
          loop.

    The tank remembers ``m_{i−1}, d_{i−1}``; on its first update it takes
    ``m_{−1} = m_0, d_{−1} = d_0`` from the inputs (the state group ``memory`` holds a flag
    for that).

    Args:
        initial_energy: ``T(0)`` [J], in ``(δ, T̄]``.
        min_energy: ``δ`` [J], > 0.
        max_energy: ``T̄`` [J], > δ.
        period: control period ``h`` [s].
    """

    def __init__(self, initial_energy, min_energy, max_energy, period=1e-3):
        super().__init__()
        self._params = core.TankParams(initial_energy, min_energy, max_energy, period)
        self._velocity = self.DeclareVectorInputPort("velocity", 6)
        self._inertia = self.DeclareVectorInputPort("inertia", 6)
        self._damping = self.DeclareVectorInputPort("damping", 6)
        self._T_index = self.DeclareDiscreteState([self._params.initial_energy])
        self._deficit_index = self.DeclareDiscreteState(1)
        # memory = [initialized, m_{i−1} (6), d_{i−1} (6)]
        self._memory_index = self.DeclareDiscreteState(13)
        self.DeclarePeriodicDiscreteUpdateEvent(self._params.period, 0.0, self._update)
        self._energy_port = self.DeclareStateOutputPort("energy", self._T_index)
        self._deficit_port = self.DeclareStateOutputPort("deficit", self._deficit_index)

    @property
    def params(self) -> core.TankParams:
        return self._params

    def set_energy(self, context, energy: float) -> None:
        """Set ``T`` [J] held in ``context`` (must lie in ``[δ, T̄]``)."""
        p = self._params
        if not p.min_energy <= energy <= p.max_energy:
            raise ValueError(f"energy: must lie in [δ, T̄], got {energy}")
        context.get_mutable_discrete_state(self._T_index).SetFromVector([energy])

    def _update(self, context, discrete_state):
        v = checked(self, self._velocity, context)
        m = checked(self, self._inertia, context)
        d = checked(self, self._damping, context)
        memory = context.get_discrete_state(self._memory_index).value()
        if memory[0]:
            m_prev, d_prev = memory[1:7], memory[7:13]
        else:
            m_prev, d_prev = m, d
        # stepped from a zero deficit: the step only adds to it (on the floor), so the held
        # deficit is read and written only then (each state access is a pybind call)
        state = core.TankState(
            float(context.get_discrete_state(self._T_index).value()[0]), 0.0, m_prev, d_prev
        )
        nxt = core.tank_step(self._params, state, v, m, d)
        discrete_state.set_value(self._T_index, [nxt.energy])
        if nxt.deficit != 0.0:
            held = float(context.get_discrete_state(self._deficit_index).value()[0])
            discrete_state.set_value(self._deficit_index, [held + nxt.deficit])
        mem = discrete_state.get_mutable_value(self._memory_index)
        mem[0] = 1.0
        mem[1:7] = m
        mem[7:13] = d

    def get_velocity_input_port(self):
        return self._velocity

    def get_inertia_input_port(self):
        return self._inertia

    def get_damping_input_port(self):
        return self._damping

    def get_energy_output_port(self):
        return self._energy_port

    def get_deficit_output_port(self):
        return self._deficit_port
