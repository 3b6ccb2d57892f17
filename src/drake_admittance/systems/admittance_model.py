"""``AdmittanceModel``: the variable admittance of eq. (4) as a Drake LeafSystem."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem

from drake_admittance.core import admittance as core
from drake_admittance.core import hold
from drake_admittance.systems._common import InvalidInputError, checked


class AdmittanceModel(LeafSystem):
    """Variable admittance ``M(t) ẍ + D(t) ẋ = F(t)`` (eq. 4), docs/design.md §Admittance.

    Periodic discrete update every ``period`` s (offset 0) calling
    :func:`drake_admittance.core.admittance.admittance_step`; every output is a state output.

    Input ports:
        - ``wrench`` (6): ``F_i``, the human's wrench on the robot at E, expressed in W,
          ``[τx, τy, τz, fx, fy, fz]`` [N·m, N].
        - ``inertia`` (6): ``m_i`` [kg·m², kg], positive.
        - ``damping`` (6): ``d_i`` [N·m·s/rad, N·s/m], non-negative.
        - ``stopped`` (1, optional): non-zero (the protective stop's code) holds the
          admittance with the arm (:mod:`drake_admittance.core.hold`): the reference becomes
          ``measured_pose`` with ``v = a = K = 0`` and ``F`` is not integrated; unconnected:
          running. The first update that reads 0 again integrates from that pose at rest.
        - ``measured_pose`` (12, optional): the measured ``X_WE`` as ``[p_WE (3) [m], R_WE row
          by row (9)]`` (the end-effector sensor's ``pose_vector``), read only while
          ``stopped``; unconnected, a held reference keeps its own pose.

    Output ports:
        - ``pose`` (abstract ``RigidTransform``): ``X_WE`` reference.
        - ``pose_vector`` (12): the same ``X_WE`` as ``[p_WE (3) [m], R_WE row by row (9)]``.
        - ``velocity`` (6): ``v_i`` = reference ``V_WE`` [rad/s, m/s].
        - ``acceleration`` (6): ``a_i`` [rad/s², m/s²].
        - ``kinetic_energy`` (1): ``K_i = ½ Σ m_{i−1} v_i²`` [J].

    A non-finite input raises :class:`~drake_admittance.systems.NonFiniteInputError`, a
    non-positive inertia or negative damping :class:`~drake_admittance.systems.InvalidInputError`,
    each naming the port and the time.

    Args:
        period: control period ``h`` [s], > 0.
        active_dofs: six booleans; inactive DOFs keep zero velocity and acceleration.
        initial_pose: default ``X_WE`` at ``t = 0`` (settable per context with
            :meth:`set_initial_pose`).
    """

    # The default pose is copied into the state, never mutated: safe as a default.
    def __init__(self, period=1e-3, active_dofs=(True,) * 6, initial_pose=RigidTransform()):  # noqa: B008
        super().__init__()
        self._params = core.AdmittanceParams(period=period, active_dofs=active_dofs)
        if not isinstance(initial_pose, RigidTransform):
            raise ValueError(f"initial_pose: expected a RigidTransform, got {initial_pose!r}")
        self._wrench = self.DeclareVectorInputPort("wrench", 6)
        self._inertia = self.DeclareVectorInputPort("inertia", 6)
        self._damping = self.DeclareVectorInputPort("damping", 6)
        self._stopped = self.DeclareVectorInputPort("stopped", 1)
        self._measured_pose = self.DeclareVectorInputPort("measured_pose", 12)
        self._v_index = self.DeclareDiscreteState(6)
        self._a_index = self.DeclareDiscreteState(6)
        self._pose_index = self.DeclareDiscreteState(self._pose_to_vector(initial_pose))
        self._K_index = self.DeclareDiscreteState(1)
        self.DeclarePeriodicDiscreteUpdateEvent(self._params.period, 0.0, self._update)
        self._pose_port = self.DeclareAbstractOutputPort(
            "pose",
            lambda: AbstractValue.Make(RigidTransform()),
            self._calc_pose,
            prerequisites_of_calc={self.discrete_state_ticket(self._pose_index)},
        )
        # the same pose as 12 numbers [p_WE (3), R_WE row by row (9)], a state output (no
        # Python call per tick), for the DLS IK
        self._pose_vector_port = self.DeclareStateOutputPort("pose_vector", self._pose_index)
        self._velocity_port = self.DeclareStateOutputPort("velocity", self._v_index)
        self._acceleration_port = self.DeclareStateOutputPort("acceleration", self._a_index)
        self._K_port = self.DeclareStateOutputPort("kinetic_energy", self._K_index)

    @property
    def params(self) -> core.AdmittanceParams:
        return self._params

    @staticmethod
    def _pose_to_vector(X: RigidTransform) -> np.ndarray:
        return np.concatenate([X.translation(), X.rotation().matrix().reshape(9)])

    def set_initial_pose(self, context, X_WE: RigidTransform) -> None:
        """Set the reference pose ``X_WE`` held in ``context`` (and zero the motion)."""
        xd = context.get_mutable_discrete_state()
        xd.get_mutable_vector(self._pose_index).SetFromVector(self._pose_to_vector(X_WE))
        for k in (self._v_index, self._a_index, self._K_index):
            xd.get_mutable_vector(k).SetZero()

    def get_state(self, context) -> core.AdmittanceState:
        """The core state held in ``context``."""
        pose = context.get_discrete_state(self._pose_index).value()
        return core.AdmittanceState(
            context.get_discrete_state(self._v_index).value(),
            context.get_discrete_state(self._a_index).value(),
            pose[:3],
            pose[3:].reshape(3, 3),
            float(context.get_discrete_state(self._K_index).value()[0]),
        )

    def _calc_pose(self, context, output):
        pose = context.get_discrete_state(self._pose_index).value()
        output.set_value(RigidTransform(RotationMatrix(pose[3:].reshape(3, 3)), pose[:3]))

    def _update(self, context, discrete_state):
        stopped = self._stopped
        if stopped.HasValue(context) and stopped.Eval(context)[0] != 0.0:
            self._hold(context, discrete_state)
            return
        F = checked(self, self._wrench, context)
        m = checked(self, self._inertia, context)
        d = checked(self, self._damping, context)
        # finite here: Python's min on the 6 floats is cheaper than numpy's reductions
        if not (min(m.tolist()) > 0.0 and min(d.tolist()) >= 0.0):
            raise InvalidInputError(
                f"{self.get_name() or 'AdmittanceModel'}: inertia must be > 0 and damping ≥ 0 "
                f"at t = {context.get_time():.6f} s, got m={m.tolist()}, d={d.tolist()}"
            )
        # the step reads the velocity and the pose only (each state access is a pybind call)
        pose = context.get_discrete_state(self._pose_index).value()
        state = core.AdmittanceState(
            context.get_discrete_state(self._v_index).value(), None, pose[:3],
            pose[3:].reshape(3, 3), 0.0,
        )  # fmt: skip
        nxt = core.admittance_step(self._params, state, F, m, d)
        discrete_state.set_value(self._v_index, nxt.velocity)
        discrete_state.set_value(self._a_index, nxt.acceleration)
        pose = discrete_state.get_mutable_value(self._pose_index)
        pose[:3] = nxt.p_WE
        if self._params.rotates:  # else R_WE stays as it is
            pose[3:] = nxt.R_WE.reshape(9)
        discrete_state.set_value(self._K_index, [nxt.kinetic_energy])

    def _hold(self, context, discrete_state):
        """A held tick: the reference at the measured pose, at rest (core.hold)."""
        if self._measured_pose.HasValue(context):
            pose = checked(self, self._measured_pose, context)
        else:
            pose = context.get_discrete_state(self._pose_index).value()
        held = hold.admittance_hold(*hold.pose_from_vector(pose))
        discrete_state.set_value(self._v_index, held.velocity)
        discrete_state.set_value(self._a_index, held.acceleration)
        discrete_state.set_value(self._pose_index, np.r_[held.p_WE, held.R_WE.reshape(9)])
        discrete_state.set_value(self._K_index, [held.kinetic_energy])

    def get_wrench_input_port(self):
        return self._wrench

    def get_inertia_input_port(self):
        return self._inertia

    def get_damping_input_port(self):
        return self._damping

    def get_stopped_input_port(self):
        return self._stopped

    def get_measured_pose_input_port(self):
        return self._measured_pose

    def get_pose_output_port(self):
        return self._pose_port

    def get_pose_vector_output_port(self):
        return self._pose_vector_port

    def get_velocity_output_port(self):
        return self._velocity_port

    def get_acceleration_output_port(self):
        return self._acceleration_port

    def get_kinetic_energy_output_port(self):
        return self._K_port
