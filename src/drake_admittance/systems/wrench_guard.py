"""``WrenchGuard``: saturation and fault handling of the sensed wrench."""

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem, ValueProducer

from drake_admittance.core import wrench_guard as core


class WrenchGuard(LeafSystem):
    """The controller's F/T fault policy (see :mod:`drake_admittance.core.wrench_guard`):
    clip each component to ``±limit`` (code 1), zero the wrench on a non-finite sample
    (code 2) or a frozen sensor (code 3), then fade it back in over ``recovery_ticks`` good
    samples.

    The outputs at tick ``n`` are computed from the input ``F_n`` and the state (a Mealy
    machine with narrow ``prerequisites_of_calc``: the input and the state only), so the
    guard adds **no delay**: the sensor's ``delay_ticks`` stay as configured and a healthy
    run is bit-identical to one without the guard. Its input is the sensor delay's (or
    low-pass's) state output, so this feedthrough closes no algebraic loop. The periodic
    update (offset 0) stores ``core.guard_step``'s next state.

    Input ports:
        - ``wrench`` (6): sensed wrench ``F_n`` [N·m, N] (may be NaN).

    Output ports:
        - ``wrench`` (6): the guarded wrench for the admittance and the passivity monitor
          [N·m, N], always finite.
        - ``fault`` (1): 0 ok, 1 saturated, 2 non-finite, 3 frozen.

    Args:
        limit: saturation bound per component (6) [N·m, N].
        frozen_ticks: consecutive identical samples that mean "frozen" (0 = off).
        recovery_ticks: good samples of fade-in before a non-finite/frozen fault clears.
        period: ``h`` [s].
    """

    def __init__(self, limit, frozen_ticks=20, recovery_ticks=100, period=1e-3):
        super().__init__()
        self._params = core.WrenchGuardParams(limit, frozen_ticks, recovery_ticks)
        self._h = float(period)
        if not self._h > 0:
            raise ValueError(f"period: must be positive, got {period!r}")
        self._in = self.DeclareVectorInputPort("wrench", 6)
        self._x = self.DeclareDiscreteState(core.state_to_vector(core.guard_initial_state()))
        self.DeclarePeriodicDiscreteUpdateEvent(self._h, 0.0, self._update)
        prereq = {self._in.ticket(), self.xd_ticket()}
        # One guard step per tick, shared by both outputs and the update (a cache entry with
        # the same narrow prerequisites), instead of one per consumer.
        self._step_cache = self.DeclareCacheEntry(
            description="guard step",
            value_producer=ValueProducer(
                allocate=lambda: AbstractValue.Make(object()), calc=self._calc_step
            ),
            prerequisites_of_calc=prereq,
        )
        self._wrench_out = self.DeclareVectorOutputPort(
            "wrench", 6, self._calc_wrench, prerequisites_of_calc=prereq
        )
        self._fault_out = self.DeclareVectorOutputPort(
            "fault", 1, self._calc_fault, prerequisites_of_calc=prereq
        )

    @property
    def params(self) -> core.WrenchGuardParams:
        return self._params

    def _calc_step(self, context, value):
        # a view of the state: the step is used (by the outputs and the update) before the
        # context's state changes, and the cache is invalidated when it does
        state = core.state_from_vector(context.get_discrete_state(self._x).value(), copy=False)
        value.set_value(core.guard_step(self._params, state, self._in.Eval(context)))

    def _step(self, context):
        return self._step_cache.Eval(context)

    def _calc_wrench(self, context, output):
        output.SetFromVector(self._step(context)[0])

    def _calc_fault(self, context, output):
        output.SetAtIndex(0, float(self._step(context)[1]))

    def _update(self, context, discrete_state):
        core.state_to_vector(self._step(context)[2], discrete_state.get_mutable_value(self._x))

    def get_wrench_output_port(self):
        return self._wrench_out

    def get_fault_output_port(self):
        return self._fault_out


__all__ = ["WrenchGuard"]
