"""``PassivityMonitor``: port work, storage and passivity margin (docs/design.md §Energy)."""

from pydrake.systems.framework import LeafSystem

from drake_admittance.core import passivity as core


class PassivityMonitor(LeafSystem):
    """Integrates the human's work on the admittance port and checks ``H_n − H_0 ≤ W_n``.

    ``W_n = Σ_{k<n} h F_k·v_{k+1}``, ``H_n = K_n + T_n``. The state holds ``W_{n−1}`` and
    ``F_{n−1}`` (the port work of step ``n−1`` needs ``v_n``, which the admittance publishes
    at tick ``n``), so ``port_work`` at tick ``n`` is ``W_{n−1} + h F_{n−1}·v_n = W_n``
    exactly, with ``v_n`` read from the admittance's state output. ``H_0`` is latched at the
    first update (until then the margin is 0).

    Input ports:
        - ``wrench`` (6): the admittance's input ``F_n`` [N·m, N].
        - ``velocity`` (6): the admittance's ``v_n`` [rad/s, m/s].
        - ``kinetic_energy`` (1): ``K_n`` [J].
        - ``tank_energy`` (1): ``T_n`` [J].

    Output ports:
        - ``port_work`` (1): ``W_n`` [J].
        - ``storage`` (1): ``H_n = K_n + T_n`` [J].
        - ``margin`` (1): ``W_n − (H_n − H_0)`` [J]; passive while
          ``margin ≥ −1e-9 (1 + |W_n|)``.

    Args:
        period: ``h`` [s].
    """

    def __init__(self, period=1e-3):
        super().__init__()
        self._h = float(period)
        self._wrench = self.DeclareVectorInputPort("wrench", 6)
        self._velocity = self.DeclareVectorInputPort("velocity", 6)
        self._K = self.DeclareVectorInputPort("kinetic_energy", 1)
        self._T = self.DeclareVectorInputPort("tank_energy", 1)
        # memory = [W_{n−1}, F_{n−1} (6), H_0, latched]
        self._memory = self.DeclareDiscreteState(9)
        self.DeclarePeriodicDiscreteUpdateEvent(self._h, 0.0, self._update)
        # Three Python callbacks per tick: ``port_work`` (read back as a cached port value by
        # ``margin`` and the update), ``margin`` and the update (``storage`` only when used).
        self._work_port = self.DeclareVectorOutputPort(
            "port_work",
            1,
            self._calc_work,
            prerequisites_of_calc={self.xd_ticket(), self._velocity.ticket()},
        )
        energy = {self._K.ticket(), self._T.ticket()}
        self._storage_port = self.DeclareVectorOutputPort(
            "storage", 1, self._calc_storage, prerequisites_of_calc=energy
        )
        self._margin_port = self.DeclareVectorOutputPort(
            "margin",
            1,
            self._calc_margin,
            prerequisites_of_calc={self.xd_ticket(), self._velocity.ticket()} | energy,
        )

    def _storage(self, context) -> float:
        return float(self._K.Eval(context)[0] + self._T.Eval(context)[0])

    def _calc_work(self, context, output):
        mem = context.get_discrete_state(self._memory).value()
        output.SetAtIndex(
            0, core.port_work_step(mem[0], mem[1:7], self._velocity.Eval(context), self._h)
        )

    def _calc_storage(self, context, output):
        output.SetAtIndex(0, self._storage(context))

    def _calc_margin(self, context, output):
        mem = context.get_discrete_state(self._memory).value()
        W = float(self._work_port.Eval(context)[0])
        H = self._storage(context)
        H0 = mem[7] if mem[8] else H
        output.SetAtIndex(0, core.passivity_margin(W, H, H0))

    def _update(self, context, discrete_state):
        mem = discrete_state.get_mutable_value(self._memory)
        mem[0] = self._work_port.Eval(context)[0]
        mem[1:7] = self._wrench.Eval(context)
        if not mem[8]:  # a copy of the context's memory: the flag as it was
            mem[7] = self._storage(context)
            mem[8] = 1.0

    def get_port_work_output_port(self):
        return self._work_port

    def get_storage_output_port(self):
        return self._storage_port

    def get_margin_output_port(self):
        return self._margin_port


__all__ = ["PassivityMonitor"]
