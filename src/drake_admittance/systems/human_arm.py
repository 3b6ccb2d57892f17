"""``HumanArm``: the human contact system (docs/design.md §Closed loop) as a discrete Drake
LeafSystem."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialForce, SpatialVelocity
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import LeafSystem

from drake_admittance.core import human as core
from drake_admittance.core.admittance import rotation_exp


class HumanArm(LeafSystem):
    """A hand holding the handle: a spring-damper to the hand's intended motion.

    ``F = K_h(t)(x_h(t) − x) + D_h(t)(ẋ_h(t) − ẋ)`` at E in W [N·m, N], with ``K_h, D_h``
    blended between relaxed and stiff levels by the scheduled episodes
    (relaxed → ramp → stiff → ramp → relaxed) and ``x_h(t)`` a sum of sines about the initial
    handle pose.

    The system is discrete (period ``h``): at tick ``n`` it reads the handle's pose and
    velocity from the plant (which has already stepped to ``x_{n+1}``), computes ``F`` for
    ``t_{n+1}`` and holds it. So the plant and every controller block see the same force, the
    one computed from the plant state of the same instant (docs/design.md §Closed loop; feasibility
    notes: a
    computed output would be evaluated at ``x_n`` by the plant and at ``x_{n+1}`` by the rest).

    Input ports:
        - ``body_poses`` (abstract): the plant's ``get_body_poses_output_port()``.
        - ``body_spatial_velocities`` (abstract): the plant's
          ``get_body_spatial_velocities_output_port()``.

    Output ports:
        - ``applied_force`` (abstract list of ``ExternallyAppliedSpatialForce``): ``F`` on
          the handle body at E, for the plant's ``applied_spatial_force`` input.
        - ``wrench`` (6): ``F`` [N·m, N], the true force before the sensor (``human_force``).
        - ``stiffness`` (6): ``K_h`` [N·m/rad, N/m] now in force.
        - ``damping`` (6): ``D_h`` [N·m·s/rad, N·s/m] now in force.
        - ``hand_pose`` (abstract ``RigidTransform``): the hand's intended pose ``X_WH``.

    Args:
        params: a :class:`drake_admittance.scenario.HumanParams`.
        body_index: index of the body that holds frame E (the wrench is applied at its origin,
            so E must be that body's origin: the massless ``handle_E`` link).
        initial_pose: ``X_WE`` at ``t = 0``, the centre of the hand's motion.
        period: ``h`` [s].
    """

    def __init__(self, params, body_index, initial_pose: RigidTransform, period=1e-3):
        super().__init__()
        self._h = float(period)
        self._body_index = body_index
        self._episodes = tuple(params.episodes)
        self._K = (np.array(params.relaxed_stiffness), np.array(params.stiff_stiffness))
        self._D = (np.array(params.relaxed_damping), np.array(params.stiff_damping))
        m = params.motion
        self._A = np.array(m.amplitudes, dtype=float).reshape(-1, 6)
        self._f = np.array(m.frequencies, dtype=float)
        self._phi = np.array(m.phases, dtype=float)
        self._ramp_in = float(m.ramp_in)
        self._p0 = initial_pose.translation().copy()
        self._R0 = initial_pose.rotation().matrix().copy()
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()])
        )
        self._velocities = self.DeclareAbstractInputPort(
            "body_spatial_velocities", AbstractValue.Make([SpatialVelocity()])
        )
        K0, D0 = self._levels(0.0)
        self._F_index = self.DeclareDiscreteState(6)
        self._K_index = self.DeclareDiscreteState(K0)
        self._D_index = self.DeclareDiscreteState(D0)
        self.DeclarePeriodicDiscreteUpdateEvent(self._h, 0.0, self._update)
        self._applied = self.DeclareAbstractOutputPort(
            "applied_force",
            lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self._calc_applied,
            prerequisites_of_calc={self.discrete_state_ticket(self._F_index)},
        )
        self._wrench = self.DeclareStateOutputPort("wrench", self._F_index)
        self._stiffness = self.DeclareStateOutputPort("stiffness", self._K_index)
        self._damping = self.DeclareStateOutputPort("damping", self._D_index)
        self._hand_pose = self.DeclareAbstractOutputPort(
            "hand_pose",
            lambda: AbstractValue.Make(RigidTransform()),
            self._calc_hand_pose,
            prerequisites_of_calc={self.time_ticket()},
        )

    def _levels(self, t):
        s = core.stiffening_level(self._episodes, t)
        K = self._K[0] + s * (self._K[1] - self._K[0])
        D = self._D[0] + s * (self._D[1] - self._D[0])
        return K, D

    def hand(self, t):
        """The hand's intended ``(p_WH [m], R_WH, V_WH [rad/s, m/s])`` at ``t`` [s]."""
        dx, V = core.hand_motion(self._A, self._f, self._phi, self._ramp_in, t)
        R = rotation_exp(dx[:3]) @ self._R0 if dx[:3].any() else self._R0
        return self._p0 + dx[3:], R, V

    def _update(self, context, discrete_state):
        t = context.get_time() + self._h
        X = self._poses.Eval(context)[self._body_index]
        V = self._velocities.Eval(context)[self._body_index]
        K, D = self._levels(t)
        p_h, R_h, V_h = self.hand(t)
        F = core.human_wrench(
            K, D, p_h, R_h, V_h, X.translation(), X.rotation().matrix(), V.get_coeffs()
        )
        discrete_state.set_value(self._F_index, F)
        discrete_state.set_value(self._K_index, K)
        discrete_state.set_value(self._D_index, D)

    def _calc_applied(self, context, output):
        F = context.get_discrete_state(self._F_index).value()
        force = ExternallyAppliedSpatialForce()
        force.body_index = self._body_index
        force.p_BoBq_B = np.zeros(3)
        force.F_Bq_W = SpatialForce(F[:3], F[3:])
        output.set_value([force])

    def _calc_hand_pose(self, context, output):
        p, R, _ = self.hand(context.get_time())
        output.set_value(RigidTransform(RotationMatrix(R), p))

    def get_applied_force_output_port(self):
        return self._applied

    def get_wrench_output_port(self):
        return self._wrench

    def get_stiffness_output_port(self):
        return self._stiffness
