"""LeafSystems between the controller and an LCM robot link (``lcmt_iiwa_status``,
``lcmt_iiwa_command``, ``lcmt_force_torque``).

- :class:`TolerantSerializer`: an LCM subscriber's serializer that turns undecodable bytes into
  a marked message (negative ``utime``) instead of an exception inside the simulator.
- :class:`LcmLinkMonitor`: validates the status and wrench messages each period
  (:mod:`drake_admittance.core.link_monitor`), outputs the joint state and wrench to use and a
  fault code; no added delay (a Mealy machine, like the wrench guard).
- :class:`EndEffectorFromJoints`: measured ``V_WE = J_WE(q) v`` and its backward difference,
  the same quantities the simulated ``EndEffectorSensor`` gives.
- :class:`JointCommandGuard`: clamps the joint command to the joint limits, holds the last
  command on a stop fault or a non-finite value.
- :class:`WrenchToForceTorque`: a 6-vector wrench into an ``lcmt_force_torque`` message.
- :class:`CommandGate` (the simulated robot's side): a command takes effect at its stamp.

Wrenches are ``[τx, τy, τz, fx, fy, fz]`` [N·m, N], the human's wrench on the robot at E,
expressed in W. Joint positions rad, velocities rad/s, torques N·m, times s (µs in messages).
"""

from __future__ import annotations

import dataclasses
import logging
import math

import numpy as np
from drake import lcmt_force_torque, lcmt_iiwa_status
from pydrake.common.value import AbstractValue
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import LeafSystem, ValueProducer
from pydrake.systems.lcm import PySerializer

from drake_admittance.core import link_monitor as core

logger = logging.getLogger(__name__)


@dataclasses.dataclass(frozen=True)
class Channels:
    """LCM channel names."""

    status: str = "IIWA_STATUS"  # lcmt_iiwa_status, robot → controller
    command: str = "IIWA_COMMAND"  # lcmt_iiwa_command, controller → robot
    force_torque: str = "FT_SENSOR"  # lcmt_force_torque, sensor → controller


class Received:
    """A decoded message, never modified after decoding: a Drake context copies its abstract
    state on every update, and a deep copy of a Python LCM message costs more than a tick's
    control, so copying returns the same object. ``msg`` is the message."""

    __slots__ = ("msg",)

    def __init__(self, msg):
        self.msg = msg

    def __deepcopy__(self, memo):
        return self

    def __copy__(self):
        return self


class _LastPacked:
    """The state a system last packed into its discrete state vector, keyed by the vector's
    bytes: reading those very bytes back gives that state instead of unpacking them again
    (one ``bytes`` comparison instead of a few dozen numpy slices per tick). Sound because
    the core's steps return their states in the unpacked form: the same types, dtypes,
    shapes and strides as ``unpack(pack(s))`` (``tests/test_state_memo.py``), so a step from
    either gives the same bits. Any other bytes (an initial state, a vector set from
    outside, another context's) are unpacked as before."""

    __slots__ = ("_key", "_state")

    def __init__(self):
        self._key, self._state = None, None

    def packed(self, x: np.ndarray, state) -> None:
        """``state`` was just packed into ``x``."""
        self._key, self._state = x.tobytes(), state

    def read(self, x: np.ndarray, unpack):
        """The state in ``x``: the one packed last if ``x`` holds its bytes, else
        ``unpack(x)``."""
        if self._key is not None and x.tobytes() == self._key:
            return self._state
        return unpack(x)


class TolerantSerializer(PySerializer):
    """``PySerializer`` whose values are :class:`Received` messages and whose ``Deserialize``
    never raises: bytes that do not decode become a default message with ``utime`` (or
    ``timestamp``) = −k for the k-th bad message, which the link monitor reports as
    malformed. ``received`` counts the messages, ``last`` is the latest (what a
    status-driven loop reads to know that, and when, the robot's status came)."""

    def __init__(self, lcm_type):
        super().__init__(lcm_type)
        self._type = lcm_type
        self.decode_errors = 0
        self.received = 0  # messages decoded (or marked) so far
        self.last = None  # the last of them (transport bookkeeping: not the system's state)

    def CreateDefaultValue(self):
        msg = self._type()  # no message yet: stamped as none can be (not "new" to the monitor)
        if hasattr(msg, "utime"):
            msg.utime = core.NO_STAMP
        return AbstractValue.Make(Received(msg))

    def Deserialize(self, buffer, abstract_value):
        try:
            msg = self._type.decode(buffer)
        except Exception as e:  # noqa: BLE001 (any decoding failure is a malformed message)
            self.decode_errors += 1
            msg = self._type()
            stamp = "utime" if hasattr(msg, "utime") else "timestamp"
            setattr(msg, stamp, -self.decode_errors)
            if hasattr(msg, "num_joints"):
                msg.num_joints = -1
            logger.warning("undecodable %s message: %s", self._type.__name__, e)
        self.received += 1
        self.last = msg
        abstract_value.set_value(Received(msg))

    def Serialize(self, abstract_value):
        return abstract_value.get_value().msg.encode()


def status_fields(msg) -> core.Status:
    """The fields of an ``lcmt_iiwa_status`` for :func:`core.link_step`."""
    return core.Status(
        int(msg.utime),
        int(msg.num_joints),
        tuple(msg.joint_position_measured),
        tuple(msg.joint_velocity_estimated),
        tuple(msg.joint_torque_measured),
    )


class LcmLinkMonitor(LeafSystem):
    """Validates the robot's status and the F/T wrench each period (see
    :mod:`drake_admittance.core.link_monitor` for the codes).

    Outputs at tick ``n`` are computed from the messages held at ``n`` and the state (narrow
    prerequisites), so the monitor adds no delay; the joint state is the statuses resampled
    at the tick's instant on the robot's clock (:meth:`set_utime_origin`;
    :func:`drake_admittance.core.link_monitor.link_step`); the periodic discrete update (offset 0)
    stores the next state (:func:`drake_admittance.core.link_monitor.link_state_to_vector`),
    so each message is judged once and the step is computed once per tick (an unrestricted
    update would change the state before the other blocks' discrete updates read the
    outputs, and the step would run a second time).

    Input ports:
        - ``status``, ``force_torque`` (abstract :class:`Received` ``lcmt_iiwa_status`` /
          ``lcmt_force_torque``): the outputs of subscribers with a :class:`TolerantSerializer`.

    Output ports:
        - ``position`` (n) [rad], ``velocity`` (n) [rad/s], ``torque`` (n) [N·m]: last good status.
        - ``wrench`` (6) [N·m, N]: the sensed wrench (zero after a wrench timeout).
        - ``fault`` (1): the link fault code.
        - ``heard`` (1): 1 once a valid status has been accepted.
        - ``state`` (``3 n + 14``): the state (a state output: row ``n + 1`` of its log holds
          tick ``n``'s ``q, v, torque`` and fault ``code``).

    Args:
        params: :class:`drake_admittance.core.link_monitor.LinkParams`.
        period: ``h`` [s].
        q0: position [rad] reported before the first valid status.
    """

    def __init__(self, params: core.LinkParams, period: float, q0=None):
        super().__init__()
        self._params = params
        n = params.num_joints
        self._status = self.DeclareAbstractInputPort(
            "status", AbstractValue.Make(Received(lcmt_iiwa_status()))
        )
        self._ft = self.DeclareAbstractInputPort(
            "force_torque", AbstractValue.Make(Received(lcmt_force_torque()))
        )
        # optional: 1 when the loop knows this tick's command goes out late (wall clock)
        self._late_in = self.DeclareVectorInputPort("late", 1)
        self._x = self.DeclareDiscreteState(
            core.link_state_to_vector(core.link_initial_state(params, q0))
        )
        self._last = _LastPacked()
        self._h = float(period)
        # σ_1 [µs]: the instant of tick 1; NaN (default): no resampling, the newest status
        # as it is (a loop on its own clock, whose ticks are not the robot's)
        self._origin = self.DeclareDiscreteState([np.nan])
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self._state_out = self.DeclareStateOutputPort("state", self._x)
        prereq = {self._status.ticket(), self._ft.ticket(), self._late_in.ticket(),
                  self.xd_ticket(), self.time_ticket()}  # fmt: skip
        self._step_cache = self.DeclareCacheEntry(
            description="link step",
            value_producer=ValueProducer(
                allocate=lambda: AbstractValue.Make(object()), calc=self._calc_step
            ),
            prerequisites_of_calc=prereq,
        )

        def out(name, size, i):
            def calc(context, output):
                output.SetFromVector(self._step_cache.Eval(context)[i])  # (arrays)

            return self.DeclareVectorOutputPort(name, size, calc, prerequisites_of_calc=prereq)

        self._q_out = out("position", n, 0)
        self._v_out = out("velocity", n, 1)
        self._tau_out = out("torque", n, 2)
        self._F_out = out("wrench", 6, 3)
        self._fault_out = self.DeclareVectorOutputPort(
            "fault",
            1,
            lambda c, o: o.SetAtIndex(0, float(self._step_cache.Eval(c)[4])),
            prerequisites_of_calc=prereq,
        )
        self._heard_out = self.DeclareVectorOutputPort(
            "heard",
            1,
            lambda c, o: o.SetAtIndex(0, float(self._step_cache.Eval(c)[5].heard)),
            prerequisites_of_calc=prereq,
        )

    @property
    def params(self) -> core.LinkParams:
        return self._params

    def set_initial_position(self, context, q0) -> None:
        """Report ``q0`` [rad] until the first valid status (per context)."""
        context.get_mutable_discrete_state(self._x).SetFromVector(
            core.link_state_to_vector(core.link_initial_state(self._params, q0))
        )

    def set_utime_origin(self, context, utime: int | None) -> None:
        """The robot-clock instant [µs] tick 1 (t = h) stands for; tick ``k`` resamples the
        statuses at ``origin + (k − 1) h`` (per context; None, the default: no resampling)."""
        x = np.nan if utime is None else float(utime)
        context.get_mutable_discrete_state(self._origin).SetFromVector([x])

    def sample_utime(self, context) -> int | None:
        """The robot-clock instant [µs] of the tick at the context's time (None without an
        origin)."""
        origin = context.get_discrete_state(self._origin).GetAtIndex(0)
        if math.isnan(origin):
            return None
        k = math.floor(context.get_time() / self._h + 1e-6)
        return int(origin) + (k - 1) * self._params.period_us

    def _calc_step(self, context, value):
        value.set_value(self._step(context))

    def _step(self, context) -> tuple:
        """This tick's :func:`drake_admittance.core.link_monitor.link_step`."""
        state = self._last.read(context.get_discrete_state(self._x).value(), self._unpack)
        msg = self._status.Eval(context).msg
        ft = self._ft.Eval(context).msg
        F = (ft.tx, ft.ty, ft.tz, ft.fx, ft.fy, ft.fz)
        late = self._late_in.HasValue(context) and self._late_in.Eval(context)[0] > 0.5
        return core.link_step(self._params, state, status_fields(msg), ft.timestamp, F,
                              self.sample_utime(context), late)  # fmt: skip

    def _unpack(self, x) -> core.LinkState:
        return core.link_state_from_vector(self._params, x)

    def _pack(self, state: core.LinkState, discrete_state) -> None:
        """``state`` into the discrete state (in place), remembered (:class:`_LastPacked`)."""
        x = discrete_state.get_mutable_value(self._x)
        core.link_state_to_vector(state, x)
        self._last.packed(x, state)

    def _update(self, context, discrete_state):
        self._pack(self._step_cache.Eval(context)[5], discrete_state)

    def get_state_output_port(self):
        return self._state_out

    def get_late_input_port(self):
        return self._late_in

    def get_status_input_port(self):
        return self._status

    def get_force_torque_input_port(self):
        return self._ft

    def get_position_output_port(self):
        return self._q_out

    def get_velocity_output_port(self):
        return self._v_out

    def get_torque_output_port(self):
        return self._tau_out

    def get_wrench_output_port(self):
        return self._F_out

    def get_fault_output_port(self):
        return self._fault_out

    def get_heard_output_port(self):
        return self._heard_out


class _EndEffectorKinematics:
    """Forward kinematics of frame ``E`` of ``plant`` for the two systems that report the
    measured end-effector motion (:class:`ArmLinkMonitor`, :class:`EndEffectorFromJoints`);
    the plant context is scratch space, overwritten by each call."""

    def __init__(self, plant, frame_E):
        self._plant, self._context, self._E = plant, plant.CreateDefaultContext(), frame_E
        self._W, self._zero = plant.world_frame(), np.zeros(3)

    def velocity(self, q, v) -> np.ndarray:
        """``V_WE = J_WE(q) v`` [rad/s, m/s] (6,)."""
        self._plant.SetPositions(self._context, q)
        J = self._plant.CalcJacobianSpatialVelocity(
            self._context, JacobianWrtVariable.kV, self._E, self._zero, self._W, self._W
        )
        return J.dot(v)  # (.dot: the BLAS call of @, the same bits, less overhead)

    def pose(self, q) -> np.ndarray:
        """``[p_WE (3) [m], R_WE row by row (9)]`` (12,)."""
        self._plant.SetPositions(self._context, q)
        X = self._E.CalcPoseInWorld(self._context)
        return np.r_[X.translation(), X.rotation().matrix().reshape(9)]


class ArmLinkMonitor(LcmLinkMonitor):
    """An :class:`LcmLinkMonitor` that also gives :class:`EndEffectorFromJoints`'s outputs
    for the joint state it reports: the same ``V_WE = J_WE(q) v``, backward difference and
    pose, computed in the monitor's own step (one cache evaluation and one update per tick
    for both, no port evaluations between two systems).

    Extra output ports: ``ee_velocity`` (6), ``ee_acceleration`` (6), ``ee_pose`` (12),
    as :class:`EndEffectorFromJoints`'s ``velocity``, ``acceleration``, ``pose``;
    ``joint_log`` (``3 n + 1``): ``[position, velocity, torque, fault]`` in one vector (what
    the log records of the link, one evaluation instead of four).

    Args:
        params, period, q0: as :class:`LcmLinkMonitor`.
        plant, frame_E: as :class:`EndEffectorFromJoints` (the controller's model).
    """

    def __init__(self, params: core.LinkParams, period: float, q0, plant, frame_E):
        super().__init__(params, period, q0)
        self._kin = _EndEffectorKinematics(plant, frame_E)
        self._V_prev = self.DeclareDiscreteState(6)  # V_WE of the tick before (0: at rest)
        prereq = {self._status.ticket(), self._ft.ticket(), self._late_in.ticket(),
                  self.xd_ticket(), self.time_ticket()}  # fmt: skip
        self._ee_V_out = self.DeclareVectorOutputPort(
            "ee_velocity", 6, lambda c, o: o.SetFromVector(self._step_cache.Eval(c)[6]),
            prerequisites_of_calc=prereq,
        )  # fmt: skip
        self._ee_A_out = self.DeclareVectorOutputPort(
            "ee_acceleration", 6, self._calc_ee_A, prerequisites_of_calc=prereq
        )
        self._ee_pose_out = self.DeclareVectorOutputPort(
            "ee_pose", 12, self._calc_ee_pose, prerequisites_of_calc=prereq
        )
        self._joint_log_out = self.DeclareVectorOutputPort(
            "joint_log", 3 * params.num_joints + 1, self._calc_joint_log,
            prerequisites_of_calc=prereq,
        )  # fmt: skip

    def _step(self, context) -> tuple:
        step = super()._step(context)
        return (*step, self._kin.velocity(step[0], step[1]))  # (…, next, V_WE)

    def _calc_ee_A(self, context, output):
        V_prev = context.get_discrete_state(self._V_prev).value()
        output.SetFromVector((self._step_cache.Eval(context)[6] - V_prev) / self._h)

    def _calc_ee_pose(self, context, output):
        output.SetFromVector(self._kin.pose(self._step_cache.Eval(context)[0]))

    def _calc_joint_log(self, context, output):
        q, v, tau, _, code = self._step_cache.Eval(context)[:5]
        x, n = output.get_mutable_value(), self._params.num_joints
        x[:n], x[n : 2 * n], x[2 * n : 3 * n], x[3 * n] = q, v, tau, code

    def _update(self, context, discrete_state):
        step = self._step_cache.Eval(context)
        self._pack(step[5], discrete_state)
        discrete_state.set_value(self._V_prev, step[6])

    def get_ee_velocity_output_port(self):
        return self._ee_V_out

    def get_ee_acceleration_output_port(self):
        return self._ee_A_out

    def get_ee_pose_output_port(self):
        return self._ee_pose_out

    def get_joint_log_output_port(self):
        """``[position (n), velocity (n), torque (n), fault (1)]``."""
        return self._joint_log_out


class EndEffectorFromJoints(LeafSystem):
    """Measured end-effector motion from measured joints, by forward kinematics of ``plant``.

    ``velocity`` at tick ``n`` is ``V_WE(q_n, v_n) = J_WE(q_n) v_n`` (spatial velocity of frame
    E in W, [rad/s, m/s]) and ``acceleration`` is ``(V_n − V_{n−1}) / h`` [rad/s², m/s²], with
    ``V_{n−1}`` held in the state (0 at start, the arm at rest): the values the simulated
    ``EndEffectorSensor`` logs for the same joint state. Outputs depend on the inputs and the
    state only (no added delay).

    Input ports: ``position`` (n) [rad], ``velocity`` (n) [rad/s].
    Output ports: ``velocity`` (6), ``acceleration`` (6), ``pose`` (12: ``[p_WE (3) [m],
    R_WE row by row (9)]``, the measured pose, for the controller's hold).

    Args:
        plant: a finalized ``MultibodyPlant`` of the arm (the controller's model).
        frame_E: its end-effector frame.
        period: ``h`` [s].
    """

    def __init__(self, plant, frame_E, period: float):
        super().__init__()
        self._kin = _EndEffectorKinematics(plant, frame_E)
        self._h = float(period)
        n = plant.num_positions()
        self._q = self.DeclareVectorInputPort("position", n)
        self._v = self.DeclareVectorInputPort("velocity", n)
        self._V_prev = self.DeclareDiscreteState(6)
        self.DeclarePeriodicDiscreteUpdateEvent(self._h, 0.0, self._update)
        prereq = {self._q.ticket(), self._v.ticket()}
        self._V_cache = self.DeclareCacheEntry(
            description="V_WE",
            value_producer=ValueProducer(
                allocate=lambda: AbstractValue.Make(np.zeros(6)), calc=self._calc_V
            ),
            prerequisites_of_calc=prereq,
        )
        self._V_out = self.DeclareVectorOutputPort(
            "velocity",
            6,
            lambda c, o: o.SetFromVector(self._V_cache.Eval(c)),
            prerequisites_of_calc=prereq,
        )
        self._A_out = self.DeclareVectorOutputPort(
            "acceleration",
            6,
            self._calc_A,
            prerequisites_of_calc=prereq | {self.xd_ticket()},
        )
        self._pose_out = self.DeclareVectorOutputPort(
            "pose", 12, self._calc_pose, prerequisites_of_calc={self._q.ticket()}
        )

    def _calc_V(self, context, value):
        value.set_value(self._kin.velocity(self._q.Eval(context), self._v.Eval(context)))

    def _calc_pose(self, context, output):
        output.SetFromVector(self._kin.pose(self._q.Eval(context)))

    def _calc_A(self, context, output):
        V_prev = context.get_discrete_state(self._V_prev).value()
        output.SetFromVector((self._V_cache.Eval(context) - V_prev) / self._h)

    def _update(self, context, discrete_state):
        discrete_state.set_value(self._V_prev, self._V_cache.Eval(context))

    def get_position_input_port(self):
        return self._q

    def get_velocity_input_port(self):
        return self._v

    def get_velocity_output_port(self):
        return self._V_out

    def get_acceleration_output_port(self):
        return self._A_out

    def get_pose_output_port(self):
        return self._pose_out


#: command guard codes: 0 passed, 1 clamped at a joint limit, 2 non-finite (held), 3 held
#: because the link faulted (a stop code)
COMMAND_OK, COMMAND_CLAMPED, COMMAND_NON_FINITE, COMMAND_HELD = range(4)


class JointCommandGuard(LeafSystem):
    """The last line before the robot: the joint command always lies within the limits and is
    finite.

    ``command`` = ``clip(desired, lower, upper)`` while ``desired`` is finite and ``link_fault``
    is not a hold code (a stop code or ``status_hold``); otherwise the last command sent (held
    in the state; ``q0`` at start).
    Feedthrough from ``desired`` (DiffIK's state output, so no algebraic loop).

    Input ports: ``desired`` (n) [rad], ``link_fault`` (1).
    Output ports: ``command`` (n) [rad], ``fault`` (1): see ``COMMAND_*``.

    Args:
        lower, upper: joint limits [rad] (n).
        period: ``h`` [s].
        q0: the command held before the first tick [rad] (n).
    """

    def __init__(self, lower, upper, period: float, q0):
        super().__init__()
        self._lo = np.array(lower, dtype=float)
        self._hi = np.array(upper, dtype=float)
        self._lo_list, self._hi_list = self._lo.tolist(), self._hi.tolist()
        n = self._lo.size
        self._desired = self.DeclareVectorInputPort("desired", n)
        self._link = self.DeclareVectorInputPort("link_fault", 1)
        self._last = self.DeclareDiscreteState(np.clip(np.asarray(q0, float), self._lo, self._hi))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        prereq = {self._desired.ticket(), self._link.ticket(), self.xd_ticket()}
        # one guard evaluation per tick, shared by both outputs and the update
        self._cache = self.DeclareCacheEntry(
            description="command guard",
            value_producer=ValueProducer(
                allocate=lambda: AbstractValue.Make(object()),
                calc=lambda c, v: v.set_value(self._guard(c)),
            ),
            prerequisites_of_calc=prereq,
        )
        self._cmd = self.DeclareVectorOutputPort(
            "command",
            n,
            lambda c, o: o.SetFromVector(self._cache.Eval(c)[0]),
            prerequisites_of_calc=prereq,
        )
        self._fault = self.DeclareVectorOutputPort(
            "fault", 1, lambda c, o: o.SetAtIndex(0, self._cache.Eval(c)[1]),
            prerequisites_of_calc=prereq,
        )

    def set_held_command(self, context, q) -> None:
        """The command to hold until the first tick [rad] (clipped to the limits)."""
        context.get_mutable_discrete_state(self._last).SetFromVector(
            np.clip(np.asarray(q, float), self._lo, self._hi)
        )

    def _guard(self, context):
        if int(self._link.Eval(context)[0]) in core.HOLD_CODES:
            return context.get_discrete_state(self._last).value().copy(), COMMAND_HELD
        q = self._desired.Eval(context)  # (a copy)
        qs = q.tolist()
        # Σ q finite ⇔ every entry is (an overflow goes to the exact test); the limit tests
        # on floats: numpy's reductions and clip cost several µs each on 7 numbers
        if not math.isfinite(sum(qs)) and not np.isfinite(q).all():
            return context.get_discrete_state(self._last).value().copy(), COMMAND_NON_FINITE
        if any(map(float.__gt__, qs, self._hi_list)) or any(map(float.__lt__, qs, self._lo_list)):
            out = np.clip(q, self._lo, self._hi)
            return out, COMMAND_CLAMPED if np.any(out != q) else COMMAND_OK
        return q, COMMAND_OK  # within the limits: clip would return q itself

    def _update(self, context, discrete_state):
        discrete_state.set_value(self._last, self._cache.Eval(context)[0])

    def get_desired_input_port(self):
        return self._desired

    def get_link_fault_input_port(self):
        return self._link

    def get_command_output_port(self):
        return self._cmd

    def get_fault_output_port(self):
        return self._fault


class CommandGate(LeafSystem):
    """The robot side of the command link: a joint command takes effect at the control tick
    it is stamped for, not when it arrives.

    Once per control period, half a plant step after each tick ``t_k`` (the instant the
    station also publishes its status), the newest received command stamped at or before
    ``t_k`` becomes the one in effect (a state output: the plant side reads it from its next
    step on, ``t_k + time_step``); a newer one waits for its own tick. A controller stamps
    each command with the tick it belongs to (``IiwaCommandSender``: its context time), so a
    command that arrives early, as an event-driven controller's answer to a status does,
    waits for its tick (the one before stays in effect until then), and the loop's timing does
    not depend on how fast the controller answered, like a driver applying the answer to
    status ``n`` in cycle ``n + 1``. One that arrives after its tick's instant takes effect at
    the next and counts as late. A message that does not decode or has the wrong joint
    count is ignored. At most one command waits: a third one arriving before the first is
    due replaces the second.

    Input port: ``message`` (abstract :class:`Received` ``lcmt_iiwa_command``, from a
    subscriber with a :class:`TolerantSerializer`).
    Output ports: ``commanded_position`` (n) [rad] (state); ``late_commands`` (1) (state).

    Args:
        num_joints: n.
        period: the control period [s]; offset: the update's offset in it [s] (half a plant
            step: :func:`drake_admittance.hardware.station.status_phase`).
        q0: the command before the first one [rad] (n).
    """

    STAMP_TOLERANCE_S = 2e-6  # the stamps are whole µs, t · 10⁶ truncated

    def __init__(self, num_joints: int, period: float, offset: float, q0):
        from drake import lcmt_iiwa_command

        super().__init__()
        n = self._n = int(num_joints)
        self._h, self._offset = float(period), float(offset)
        self._msg = self.DeclareAbstractInputPort(
            "message", AbstractValue.Make(Received(lcmt_iiwa_command()))
        )
        q0 = np.asarray(q0, float)
        self._q = self.DeclareDiscreteState(q0)  # in effect
        # [waiting q (n) | its stamp (−1: none), last stamp seen, late commands]
        self._x = self.DeclareDiscreteState(np.r_[q0, -1.0, -1.0, 0.0])
        self.DeclarePeriodicDiscreteUpdateEvent(self._h, self._offset, self._update)
        self._q_out = self.DeclareStateOutputPort("commanded_position", self._q)
        self._late = self.DeclareVectorOutputPort(
            "late_commands", 1,
            lambda c, o: o.SetAtIndex(0, c.get_discrete_state(self._x).value()[n + 2]),
            prerequisites_of_calc={self.xd_ticket()},
        )  # fmt: skip

    def set_command(self, context, q) -> None:
        """The command in effect before the first message [rad] (per context)."""
        context.get_mutable_discrete_state(self._q).SetFromVector(np.asarray(q, float))

    def _valid(self, msg) -> bool:
        q = msg.joint_position
        return msg.utime >= 0 and msg.num_joints == self._n and len(q) == self._n and all(
            np.isfinite(q))  # fmt: skip

    def _update(self, context, discrete_state):
        n = self._n
        q = context.get_discrete_state(self._q).value().copy()
        x = context.get_discrete_state(self._x).value().copy()
        tick = context.get_time() - self._offset + self.STAMP_TOLERANCE_S  # t_k, and a bit
        waiting = [(x[n], x[:n])] if x[n] >= 0 else []
        msg = self._msg.Eval(context).msg
        if self._valid(msg) and msg.utime > x[n + 1]:  # new (an older stamp is stale)
            x[n + 1] = msg.utime
            if msg.utime * 1e-6 < tick - self._h:  # it missed its own tick
                x[n + 2] += 1
            if not waiting or msg.utime > waiting[0][0]:
                waiting.append((float(msg.utime), np.array(msg.joint_position, dtype=float)))
        due = [w for w in waiting if w[0] * 1e-6 <= tick]
        later = [w for w in waiting if w[0] * 1e-6 > tick]
        if due:
            q = due[-1][1]
        x[n] = -1.0
        if later:
            x[n], x[:n] = later[-1][0], later[-1][1]
        discrete_state.set_value(self._q, q)
        discrete_state.set_value(self._x, x)

    def get_message_input_port(self):
        return self._msg

    def get_commanded_position_output_port(self):
        return self._q_out

    def get_late_commands_output_port(self):
        return self._late


class WrenchToForceTorque(LeafSystem):
    """``wrench`` (6) [N·m, N] → abstract ``lcmt_force_torque`` (``timestamp`` = t in µs)."""

    def __init__(self):
        super().__init__()
        self._F = self.DeclareVectorInputPort("wrench", 6)
        self.DeclareAbstractOutputPort(
            "force_torque", lambda: AbstractValue.Make(lcmt_force_torque()), self._calc
        )

    def _calc(self, context, output):
        F = self._F.Eval(context)
        msg = lcmt_force_torque()
        msg.timestamp = int(round(context.get_time() * 1e6))
        msg.tx, msg.ty, msg.tz, msg.fx, msg.fy, msg.fz = (float(x) for x in F)
        output.set_value(msg)


__all__ = [
    "ArmLinkMonitor",
    "COMMAND_CLAMPED",
    "COMMAND_HELD",
    "COMMAND_NON_FINITE",
    "COMMAND_OK",
    "Channels",
    "CommandGate",
    "CoreControllerSystem",
    "EndEffectorFromJoints",
    "JointCommandGuard",
    "LcmLinkMonitor",
    "Received",
    "TolerantSerializer",
    "WrenchToForceTorque",
    "status_fields",
]


_STATUS_HOLD, _STATUS_LATE = core.STATUS_HOLD, core.STATUS_LATE


def _filters_only(held, stepped):
    """The robust strategy's state after a tick whose decisions wait: ``held``'s events,
    ``m, d``, targets, timers and band powers with ``stepped``'s high-pass filter state: the
    filter keeps running on the measurement (the first tick after the wait sees no jump in
    its input), while the powers that the decisions read do not take in the late ticks. None
    without the robust strategy."""
    if held is None:
        return None
    return held._replace(filter1=stepped.filter1, filter2=stepped.filter2, psi=stepped.psi)


def _adapting(s):
    """The part of a core ``ControllerState`` that holds ``m, d``: the adapter's, or the
    robust or scheduled strategy's."""
    if s.robust is not None:
        return s.robust
    return s.adapter if s.scheduled is None else s.scheduled


def _waiting(state, nxt):
    """``nxt`` after a ``status_late`` tick from ``state``: detection off, the strategy's
    decisions held, its filters run on (:func:`_filters_only`,
    :func:`drake_admittance.core.scheduled.filters_only`)."""
    sch = nxt.scheduled
    if sch is not None:
        from drake_admittance.core.scheduled import filters_only

        sch = filters_only(state.scheduled, sch)
    return nxt._replace(adapter=state.adapter, detected=False, scheduled=sch,
                        robust=_filters_only(state.robust, nxt.robust))  # fmt: skip


def _probed(pose: np.ndarray, probe: np.ndarray) -> np.ndarray:
    """The reference pose ``[p (3) m, R row by row (9)]`` with the scheduled strategy's probe
    ``[θ (3) rad, p (3) m]`` added: ``p + p_probe``, ``R = exp([θ]×) R`` (the arithmetic of
    :class:`drake_admittance.systems.scheduled_adapter.ProbedPose`)."""
    from drake_admittance.core.admittance import rotation_exp

    out = pose.copy()
    out[:3] += probe[3:]
    if probe[0] or probe[1] or probe[2]:
        out[3:] = (rotation_exp(probe[:3]) @ pose[3:].reshape(3, 3)).reshape(9)
    return out


class CoreControllerSystem(LeafSystem):
    """The four controller blocks, the wrench guard and the passivity bookkeeping in one
    LeafSystem: :func:`drake_admittance.core.controller.controller_step` once per period (a
    periodic discrete update, offset 0, like the systems it replaces: a discrete update is
    what DiffIK must see one tick later; the core's ``ControllerState`` is held as the
    vector of :func:`drake_admittance.core.controller.state_to_vector`).

    The same arithmetic as the separate ``WrenchGuard``, ``AdmittanceModel``, ``EnergyTank``,
    ``OscillationDetector``, ``ParameterAdapter`` and ``PassivityMonitor`` systems (the core
    controller reproduces their log exactly), at a fraction of their per-tick cost (one Python
    update instead of six, no port evaluations between them).

    Input ports: ``wrench`` (6) [N·m, N] (sensed, unguarded), ``measured_velocity`` (6)
    [rad/s, m/s], ``measured_acceleration`` (6) [rad/s², m/s²]; optional ``link_fault`` (1)
    and ``measured_pose`` (12, ``[p_WE, R_WE row by row]`` [m]): on ``status_hold`` the tick
    holds with the arm (the core controller's ``hold``: the reference at the measured pose,
    at rest, nothing detected or adapted; :mod:`drake_admittance.core.hold`); on ``status_late``
    it steps with the detection off and the strategy's decisions held (``m, d``, its events,
    timers and band powers; its high-pass runs on): a late command shows in the arm's
    motion, which is not oscillation.
    With the ``scheduled`` strategy (``params.scheduled``, probe amplitude > 0) the
    ``pose_vector`` the DLS IK reads carries the probe at the time of the tick it commands,
    ``probe_offset(t_n)`` for the state of tick ``n`` (held on a ``status_hold`` tick, as
    the diagram's ``ScheduledAdapter`` holds it), as ``simulate``'s ``ProbedPose`` adds it;
    the admittance's own state (and ``pose``, the port's energy accounting) has none.
    Output ports (state outputs unless noted): ``state`` (the packed state vector, logged
    instead of the outputs below: ``outputs_from_state_rows`` gives them back),
    ``pose`` (abstract ``RigidTransform``,
    ``X_WE``), ``pose_vector`` (12, ``[p_WE, R_WE row by row]``), ``velocity``,
    ``acceleration``, ``kinetic_energy``, ``index`` (ψ), ``detected``,
    ``inertia``, ``damping``, ``tank_energy``, ``deficit``, ``port_work``, ``margin``;
    ``wrench`` (6) and ``fault`` (1): the guarded wrench of this tick and the guard's code
    (from the input and the state: no delay, as the ``WrenchGuard``); ``guarded`` (7): both
    in one vector (one evaluation for the log).

    Args:
        params: a :class:`drake_admittance.core.controller.ControllerParams` with a guard.
        p_WE, R_WE: the default initial pose [m] (settable per context).
    """

    def __init__(self, params, p_WE, R_WE=None):
        from pydrake.math import RigidTransform, RotationMatrix

        from drake_admittance.core import controller as cc
        from drake_admittance.core import wrench_guard as wg

        super().__init__()
        if params.guard is None:
            raise ValueError("params: the LCM controller needs the wrench guard (guard=True)")
        self._cc, self._wg = cc, wg
        self._params = params
        self._F = self.DeclareVectorInputPort("wrench", 6)
        self._V = self.DeclareVectorInputPort("measured_velocity", 6)
        self._A = self.DeclareVectorInputPort("measured_acceleration", 6)
        self._link = self.DeclareVectorInputPort("link_fault", 1)
        self._pose_in = self.DeclareVectorInputPort("measured_pose", 12)
        x0 = cc.state_to_vector(cc.controller_initial_state(params, p_WE, R_WE))
        self._x = self.DeclareDiscreteState(x0)
        # the pose entries of the packed state, [12:24], beside it for a state output (no
        # Python per tick, as AdmittanceModel's pose_vector): written with it
        self._pose_x = self.DeclareDiscreteState(x0[12:24])
        self._probe = None  # the scheduled strategy's probe [θ rad, p m] (a state of its own)
        sch = params.scheduled
        if sch is not None and sch.probe_amplitude > 0.0:
            from drake_admittance.core.scheduled import probe_offset

            self._probe_offset = probe_offset
            self._probe = self.DeclareDiscreteState(probe_offset(sch, 0.0))

        self.DeclarePeriodicDiscreteUpdateEvent(params.admittance.period, 0.0, self._update)
        # the packed state as a state output (no Python per tick): what the log records
        self._state_out = self.DeclareStateOutputPort("state", self._x)
        st = {self.xd_ticket()}
        self._last = _LastPacked()  # the state _update packed last
        self._state_cache = self.DeclareCacheEntry(
            description="controller state",
            value_producer=ValueProducer(
                allocate=lambda: AbstractValue.Make(object()),
                calc=lambda c, v: v.set_value(
                    self._last.read(c.get_discrete_state(self._x).value(), cc.state_from_vector)
                ),
            ),
            prerequisites_of_calc=st,
        )

        def vec(name, size, f):
            def calc(context, output):
                output.SetFromVector(np.atleast_1d(f(self._state_cache.Eval(context))))

            return self.DeclareVectorOutputPort(name, size, calc, prerequisites_of_calc=st)

        def calc_pose(context, output):
            a = self._state_cache.Eval(context).admittance
            output.set_value(RigidTransform(RotationMatrix(a.R_WE), a.p_WE))

        self._pose = self.DeclareAbstractOutputPort(
            "pose", lambda: AbstractValue.Make(RigidTransform()), calc_pose,
            prerequisites_of_calc=st,
        )  # fmt: skip
        # [p_WE (3), R_WE row by row (9)] of the packed state, for the DLS IK
        self._pose_vector = self.DeclareStateOutputPort("pose_vector", self._pose_x)
        self._out = {
            "velocity": vec("velocity", 6, lambda s: s.admittance.velocity),
            "acceleration": vec("acceleration", 6, lambda s: s.admittance.acceleration),
            "kinetic_energy": vec("kinetic_energy", 1, lambda s: s.admittance.kinetic_energy),
            "index": vec("index", 1, lambda s: s.psi),
            "detected": vec("detected", 1, lambda s: 1.0 if s.detected else 0.0),
            "inertia": vec("inertia", 6, lambda s: _adapting(s).inertia),
            "damping": vec("damping", 6, lambda s: _adapting(s).damping),
            "tank_energy": vec("tank_energy", 1, lambda s: s.tank.energy),
            "deficit": vec("deficit", 1, lambda s: s.tank.deficit),
            "port_work": vec("port_work", 1, lambda s: s.port_work),
            "margin": vec("margin", 1, lambda s: cc.controller_output(s).passivity_margin),
        }
        self._declare_guard_outputs()

    def _declare_guard_outputs(self):
        """``wrench`` and ``fault``: this tick's guard step (from the input and the state)."""
        fin = {self._F.ticket(), self.xd_ticket()}
        self._guard_cache = self.DeclareCacheEntry(
            description="guard step",
            value_producer=ValueProducer(
                allocate=lambda: AbstractValue.Make(object()), calc=self._calc_guard
            ),
            prerequisites_of_calc=fin,
        )
        self._out["wrench"] = self.DeclareVectorOutputPort(
            "wrench", 6, lambda c, o: o.SetFromVector(self._guard_cache.Eval(c)[0]),
            prerequisites_of_calc=fin,
        )  # fmt: skip
        self._out["fault"] = self.DeclareVectorOutputPort(
            "fault", 1, lambda c, o: o.SetAtIndex(0, float(self._guard_cache.Eval(c)[1])),
            prerequisites_of_calc=fin,
        )  # fmt: skip
        self._out["guarded"] = self.DeclareVectorOutputPort(  # both in one (for the log)
            "guarded", 7, self._calc_guarded, prerequisites_of_calc=fin
        )

    def _calc_guarded(self, context, output):
        F, fault = self._guard_cache.Eval(context)[:2]
        x = output.get_mutable_value()
        x[:6], x[6] = F, fault

    def _calc_guard(self, context, value):
        s = self._state_cache.Eval(context)
        F = self._F.Eval(context)  # (a new array: the guard may keep it in its state)
        value.set_value(self._wg.guard_step(self._params.guard, s.guard, F))

    def set_initial_pose(self, context, X_WE) -> None:
        """Start at rest at ``X_WE`` (per context)."""
        s = self._cc.controller_initial_state(
            self._params, X_WE.translation(), X_WE.rotation().matrix()
        )
        x = self._cc.state_to_vector(s)
        context.get_mutable_discrete_state(self._x).SetFromVector(x)
        pose = x[12:24]
        if self._probe is not None:  # the probe of the run's start, t = 0
            probe = self._probe_offset(self._params.scheduled, 0.0)
            context.get_mutable_discrete_state(self._probe).SetFromVector(probe)
            pose = _probed(pose, probe)
        context.get_mutable_discrete_state(self._pose_x).SetFromVector(pose)

    def _update(self, context, discrete_state):
        link = int(self._link.Eval(context)[0]) if self._link.HasValue(context) else 0
        state = self._state_cache.Eval(context)
        hold = link == _STATUS_HOLD  # the core's hold: with the arm, at rest, nothing adapts
        # the guard's step of this tick is the one the wrench/fault outputs already computed
        F, fault, guard = self._guard_cache.Eval(context)
        nxt = self._cc.controller_step(
            self._params, state, F, self._V.Eval(context), self._A.Eval(context),
            hold=hold, X_WE=self._pose_in.Eval(context) if hold else None,
            guarded=(fault, guard),
        )  # fmt: skip
        if link == _STATUS_LATE:  # lateness is not oscillation: detection and m, d held
            nxt = _waiting(state, nxt)
        x = discrete_state.get_mutable_value(self._x)
        self._cc.state_to_vector(nxt, x)  # in place
        self._last.packed(x, nxt)
        if self._probe is None:
            discrete_state.set_value(self._pose_x, x[12:24])
            return
        probe = discrete_state.get_mutable_value(self._probe)
        if not hold:  # the probe at t_{n+1}, as ScheduledAdapter's (held while held)
            probe[:] = self._probe_offset(
                self._params.scheduled, context.get_time() + self._params.admittance.period
            )
        discrete_state.set_value(self._pose_x, _probed(x[12:24], probe))

    def get_state_output_port(self):
        """The packed state (:func:`drake_admittance.core.controller.state_to_vector`)."""
        return self._state_out

    def get_pose_output_port(self):
        return self._pose

    def get_pose_vector_output_port(self):
        return self._pose_vector

    def output(self, name: str):
        """The output port ``name`` (see the class docstring)."""
        return self._out[name]
