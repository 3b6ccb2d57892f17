"""``ProtectiveStop``: the robot controller's latched protective stop as a Drake LeafSystem."""

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import InputPortIndex, LeafSystem

from drake_admittance.core import protective_stop as core


class ProtectiveStop(LeafSystem):
    """Trips on a joint velocity or torque limit, then brakes and holds (see
    :mod:`drake_admittance.core.protective_stop`).

    Sits on the position loop's desired state: while running the command is its input,
    unchanged, so a run that never trips is bit-identical to one without the stop. The
    periodic update (offset 0) at ``t_n`` runs ``core.stop_step`` on the plant's measured
    ``q, v`` and net torque ``τ`` — the plant's outputs then already hold ``t_{n+1}``, so the
    step gets the time ``t_n + h``; from the tick after a trip the command is the controlled
    stop — a uniform deceleration to rest over ``params.braking_time``, then a hold — for
    good (latched discrete state). The update also stores the stop's command for
    ``t_{n+1}`` (``core.command`` at ``(n + 1) h``) in the ``stop_command`` state.

    In the closed loop (:func:`drake_admittance.diagram.AddProtectiveStop`) the command is
    switched in C++: a ``PortSwitch`` passes the reference while ``selector`` is 0 and
    ``stop_command`` once it is 1, so no Python runs when the position loop (and the
    integrator stages of its PID) evaluate the desired state. ``desired_state`` is the same
    switch as a Python output, for using the stop on its own (a Mealy output with the narrow
    prerequisites input + state: it does not depend on the measured inputs, so no algebraic
    loop closes). The stop starts from the ``desired_state`` input at the trip, advanced by
    ``h`` (``core.start_from_reference``: bumpless, the loop keeps resisting the hand's load).

    Input ports:
        - ``desired_state`` (2n): ``[q̄, q̄̇]`` [rad, rad/s] for the position loop.
        - ``estimated_state`` (2n): the plant's ``[q, v]`` [rad, rad/s].
        - ``actuation`` (n): the plant's net (effort-clamped) actuation [N·m].

    Output ports:
        - ``desired_state`` (2n): the command [rad, rad/s].
        - ``protective_stop`` (1): 0 running, 1 tripped on a joint velocity limit, 2 on a
          joint torque limit (state output, latched).
        - ``stop_command`` (2n): the controlled stop's command [rad, rad/s] (state output;
          meaningful once tripped).
        - ``selector`` (abstract ``InputPortIndex``): 1 while running, 2 once tripped: the
          input of a ``PortSwitch`` whose inputs are declared in the order (reference,
          ``stop_command``) after its selector (input 0).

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
        self._command = self.DeclareDiscreteState(np.zeros(2 * n))
        self.DeclarePeriodicDiscreteUpdateEvent(self._h, 0.0, self._update)
        self._out = self.DeclareVectorOutputPort(
            "desired_state",
            2 * n,
            self._calc_command,
            prerequisites_of_calc={self._desired.ticket(), self.xd_ticket()},
        )
        self._stop_out = self.DeclareStateOutputPort("protective_stop", self._code)
        self._command_out = self.DeclareStateOutputPort("stop_command", self._command)
        # a PortSwitch's inputs: 0 is the selector itself, then the reference and the stop's command
        self._selections = (InputPortIndex(1), InputPortIndex(2))
        self._selector_out = self.DeclareAbstractOutputPort(
            "selector",
            lambda: AbstractValue.Make(InputPortIndex(1)),
            self._calc_selector,
            prerequisites_of_calc={self.discrete_state_ticket(self._code)},
        )

    @property
    def params(self) -> core.ProtectiveStopParams:
        return self._params

    def stop_state(self, context) -> core.StopState:
        """The stop's state in ``context`` (this system's context)."""
        code = context.get_discrete_state(self._code).value()
        rest = context.get_discrete_state(self._rest).value()
        return core.state_from_vector(np.concatenate([code, rest]))

    def _update(self, context, discrete_state):
        code = context.get_discrete_state(self._code).value()[0]
        if code != core.RUNNING:  # latched: only the braking ramp moves on
            state = self.stop_state(context)
        else:
            n, rest = self._n, context.get_discrete_state(self._rest).value()
            running = core.StopState(core.RUNNING, math.nan, -1, rest[2 : 2 + n],
                                     rest[2 + n : 2 + 2 * n], rest[2 + 2 * n :])  # fmt: skip
            x = self._state.Eval(context)
            # The discrete plant's outputs already hold the state of t_{n+1} when the
            # updates of t_n run (as HumanArm notes), so the measurement is that of t_n + h:
            # the trip time then matches the logged row whose q̇ tripped, and the braking
            # ramp starts there.
            state = core.stop_step(self._params, running, context.get_time() + self._h,
                                   x[:n], x[n:], self._tau.Eval(context))  # fmt: skip
            if state.code == core.RUNNING:  # time, joint and q_hold stay as they are
                out = discrete_state.get_mutable_value(self._rest)
                out[2 + n : 2 + 2 * n] = state.v_last
                out[2 + 2 * n :] = state.saturated_ticks
                return
            # tripped now: brake from the command being tracked, advanced to t_{n+1} like
            # the measurement (bumpless; docs/safety.md §4)
            ref = self._desired.Eval(context)
            state = core.start_from_reference(
                self._params, state, ref[:n] + self._h * ref[n:], ref[n:]
            )
            vec = core.state_to_vector(state)
            discrete_state.set_value(self._code, vec[:1])
            discrete_state.set_value(self._rest, vec[1:])
        # the time of tick n + 1 as the Simulator computes it (k h, not t_n + h: the ramp then
        # matches a command evaluated at that tick's context time bit for bit)
        t_next = (round(context.get_time() / self._h) + 1) * self._h
        discrete_state.set_value(self._command, core.command(self._params, state, None, t_next))

    def _calc_command(self, context, output):
        if context.get_discrete_state(self._code).value()[0] == core.RUNNING:
            output.SetFromVector(self._desired.Eval(context))
        else:
            output.SetFromVector(context.get_discrete_state(self._command).value())

    def _calc_selector(self, context, output):
        code = context.get_discrete_state(self._code).value()[0]
        output.set_value(self._selections[0 if code == core.RUNNING else 1])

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

    def get_stop_command_output_port(self):
        return self._command_out

    def get_selector_output_port(self):
        return self._selector_out
