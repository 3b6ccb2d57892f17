"""``ProtectiveStop``: the robot controller's latched protective stop as a Drake LeafSystem."""

import numpy as np
from pydrake.systems.framework import LeafSystem

from drake_admittance.core import protective_stop as core


class ProtectiveStop(LeafSystem):
    """Trips on a joint velocity or torque limit, then brakes and holds (see
    :mod:`drake_admittance.core.protective_stop`).

    Sits on the position loop's desired state: while running its ``desired_state`` output is
    its input, unchanged (a Mealy output with the narrow prerequisites input + state, so a run
    that never trips is bit-identical to one without the stop, and no algebraic loop closes:
    it does not depend on the measured inputs). The periodic update (offset 0) at ``t_n``
    runs ``core.stop_step`` on the plant's measured ``q, v`` and net torque ``τ`` — the
    plant's outputs then already hold ``t_{n+1}``, so the step gets the time ``t_n + h``;
    from the tick after a trip the output is the controlled stop — a uniform deceleration to rest
    over ``params.braking_time``, then a hold — for good (latched discrete state). The stop
    starts from the ``desired_state`` input at the trip, advanced by ``h``
    (``core.start_from_reference``: bumpless, the loop keeps resisting the hand's load).

    Input ports:
        - ``desired_state`` (2n): ``[q̄, q̄̇]`` [rad, rad/s] for the position loop.
        - ``estimated_state`` (2n): the plant's ``[q, v]`` [rad, rad/s].
        - ``actuation`` (n): the plant's net (effort-clamped) actuation [N·m].

    Output ports:
        - ``desired_state`` (2n): the command [rad, rad/s].
        - ``protective_stop`` (1): 0 running, 1 tripped on a joint velocity limit, 2 on a
          joint torque limit (state output, latched).

    Args:
        params: a :class:`drake_admittance.core.protective_stop.ProtectiveStopParams`.
        period: ``h`` [s].
    """

    def __init__(self, params: core.ProtectiveStopParams, period=1e-3):
        super().__init__()
        self._params = params
        self._h = float(period)
        if not self._h > 0:
            raise ValueError(f"period: must be positive, got {period!r}")
        n = params.num_joints
        self._n = n
        self._desired = self.DeclareVectorInputPort("desired_state", 2 * n)
        self._state = self.DeclareVectorInputPort("estimated_state", 2 * n)
        self._tau = self.DeclareVectorInputPort("actuation", n)
        x0 = core.stop_initial_state(n)
        self._code = self.DeclareDiscreteState(np.array([float(x0.code)]))
        self._rest = self.DeclareDiscreteState(core.state_to_vector(x0)[1:])
        self.DeclarePeriodicDiscreteUpdateEvent(self._h, 0.0, self._update)
        self._out = self.DeclareVectorOutputPort(
            "desired_state",
            2 * n,
            self._calc_command,
            prerequisites_of_calc={self._desired.ticket(), self.xd_ticket(), self.time_ticket()},
        )
        self._stop_out = self.DeclareStateOutputPort("protective_stop", self._code)

    @property
    def params(self) -> core.ProtectiveStopParams:
        return self._params

    def stop_state(self, context) -> core.StopState:
        """The stop's state in ``context`` (this system's context)."""
        code = context.get_discrete_state(self._code).value()
        rest = context.get_discrete_state(self._rest).value()
        return core.state_from_vector(np.concatenate([code, rest]))

    def _update(self, context, discrete_state):
        state = self.stop_state(context)
        if state.code != core.RUNNING:
            return  # latched: nothing changes
        x = self._state.Eval(context)
        # The discrete plant's outputs already hold the state of t_{n+1} when the updates of
        # t_n run (as HumanArm notes), so the measurement is that of t_n + h: the trip time
        # then matches the logged row whose q̇ tripped, and the braking ramp starts there.
        nxt = core.stop_step(
            self._params,
            state,
            context.get_time() + self._h,
            x[: self._n],
            x[self._n :],
            self._tau.Eval(context),
        )
        if nxt.code != core.RUNNING:  # tripped now: brake from the command being tracked
            # (bumpless; docs/safety.md §4), advanced to t_{n+1} like the measurement
            ref = self._desired.Eval(context)
            n = self._n
            nxt = core.start_from_reference(
                self._params, nxt, ref[:n] + self._h * ref[n:], ref[n:]
            )
        vec = core.state_to_vector(nxt)
        discrete_state.set_value(self._code, vec[:1])
        discrete_state.set_value(self._rest, vec[1:])

    def _calc_command(self, context, output):
        state = self.stop_state(context)
        output.SetFromVector(
            core.command(self._params, state, self._desired.Eval(context), context.get_time())
        )

    def get_desired_state_input_port(self):
        return self._desired

    def get_estimated_state_input_port(self):
        return self._state

    def get_actuation_input_port(self):
        return self._tau

    def get_desired_state_output_port(self):
        return self._out

    def get_protective_stop_output_port(self):
        return self._stop_out
