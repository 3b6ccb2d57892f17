"""``SensorFaultInjector``: scheduled F/T-sensor faults (spike, NaN, frozen, bias)."""

from pydrake.systems.framework import LeafSystem

from drake_admittance.core import sensor_faults as core


class SensorFaultInjector(LeafSystem):
    """Applies a fault schedule to the sensed wrench (:mod:`drake_admittance.core.sensor_faults`).

    Sits in the sensor model between the low-pass and the delay (``diagram.AddForceSensor``),
    so a NaN never enters the filter's state and a fault reaches the controller exactly
    ``sensor.delay_ticks`` periods later, like a real sensor's transport delay.

    The output at tick ``n`` is ``inject(schedule, n, F_n, held)``: a direct feedthrough of the
    input (prerequisites: the input, the state and the time only). The state is the sample
    a ``frozen`` event repeats, latched by the periodic update at the event's first tick.

    Input ports:
        - ``wrench`` (6): healthy sensed wrench ``F_n`` [N·m, N].

    Output ports:
        - ``wrench`` (6): faulty wrench [N·m, N] (may hold NaN during a ``nan`` event).

    Args:
        events: the scenario's ``FaultEvent`` s (kind, start [s], duration [s], magnitude,
            direction).
        period: ``h`` [s].
    """

    def __init__(self, events, period=1e-3):
        super().__init__()
        self._params = core.SensorFaultParams.from_events(events, period)
        self._in = self.DeclareVectorInputPort("wrench", 6)
        # [held (6), holding]
        self._held = self.DeclareDiscreteState(7)
        self.DeclarePeriodicDiscreteUpdateEvent(self._params.period, 0.0, self._update)
        self._out = self.DeclareVectorOutputPort(
            "wrench",
            6,
            self._calc,
            prerequisites_of_calc={self._in.ticket(), self.xd_ticket(), self.time_ticket()},
        )

    @property
    def params(self) -> core.SensorFaultParams:
        return self._params

    def _calc(self, context, output):
        n = core.tick_of(self._params, context.get_time())
        x = context.get_discrete_state(self._held).value()
        held = x[:6] if x[6] else None
        output.SetFromVector(core.inject(self._params, n, self._in.Eval(context), held))

    def _update(self, context, discrete_state):
        n = core.tick_of(self._params, context.get_time())
        x = discrete_state.get_mutable_value(self._held)
        if core.frozen_active(self._params, n):
            if not x[6]:
                x[:6] = self._in.Eval(context)
                x[6] = 1.0
        else:
            x[6] = 0.0

    def get_wrench_output_port(self):
        return self._out


__all__ = ["SensorFaultInjector"]
