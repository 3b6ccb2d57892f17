"""``HumanArm``: the human contact system (docs/design.md §Closed loop) as a discrete Drake
LeafSystem."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialForce, SpatialVelocity
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import LeafSystem

from drake_admittance import robot
from drake_admittance.core import human as core
from drake_admittance.core import viapoints
from drake_admittance.core.admittance import rotation_exp
from drake_admittance.systems._plant_body import PlantBodyReader


class HumanArm(LeafSystem):
    """A hand holding the handle: a spring-damper to the hand's intended motion.

    ``F = K_h(t)(x_h(t) − x) + D_h(t)(ẋ_h(t) − ẋ)`` at E in W [N·m, N], saturated at the
    hand's strength ``params.max_force`` [N] / ``params.max_torque`` [N·m], with ``K_h, D_h``
    blended between relaxed and stiff levels by the scheduled episodes
    (relaxed → ramp → stiff → ramp → relaxed) and ``x_h(t)`` a sum of sines about the initial
    handle pose, or, when ``params.via_points`` is not empty, minimum-jerk moves through those
    poses with a dwell at each (:mod:`drake_admittance.core.viapoints`).

    The system is discrete (period ``h``): at tick ``n`` it reads the handle's pose and
    velocity from the plant (which has already stepped to ``x_{n+1}``), computes ``F`` for
    ``t_{n+1}`` and holds it. So the plant and every controller block see the same force, the
    one computed from the plant state of the same instant (docs/design.md §Closed loop; feasibility
    notes: a
    computed output would be evaluated at ``x_n`` by the plant and at ``x_{n+1}`` by the rest).

    Input ports (with ``plant``, the default of the closed loop):
        - ``plant_state`` (2n): the plant's ``get_state_output_port()`` ``[q, v]`` [rad,
          rad/s]; the handle's pose and spatial velocity come from a scratch context of
          ``plant`` set to it (one body's kinematics, the same numbers as the plant's body
          outputs, without converting the whole list of bodies to Python every tick).

    Without ``plant``:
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
        plant: the (finalized) ``MultibodyPlant`` the hand holds, or None for the abstract
            body inputs.
    """

    def __init__(self, params, body_index, initial_pose: RigidTransform, period=1e-3, plant=None):
        super().__init__()
        self._h = float(period)
        self._body_index = body_index
        self._episodes = tuple(params.episodes)
        self._K = (np.array(params.relaxed_stiffness), np.array(params.stiff_stiffness))
        self._D = (np.array(params.relaxed_damping), np.array(params.stiff_damping))
        self._dK = self._K[1] - self._K[0]  # the blend's constant differences
        self._dD = self._D[1] - self._D[0]
        m = params.motion
        A = np.array(m.amplitudes, dtype=float).reshape(-1, 6)
        self._motion = core.HandSines(A, m.frequencies, m.phases, float(m.ramp_in))
        self._max_force = float(params.max_force)  # N, the hand's strength (docs/safety.md)
        self._max_torque = float(params.max_torque)  # N·m
        self._turns = bool(A[:, :3].any())  # else the hand's rotation offset is 0
        self._via = None  # the via-point motion, which replaces the sines when given
        if params.via_points:
            v = params.via_points
            self._via = viapoints.ViaPointPlan(
                [p.offset for p in v], [p.move for p in v], [p.dwell for p in v]
            )
        self._p0 = initial_pose.translation().copy()
        self._R0 = initial_pose.rotation().matrix().copy()
        self._reader = None if plant is None else PlantBodyReader(self, plant, body_index)
        if plant is None:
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
        self._force = ExternallyAppliedSpatialForce()  # reused: only F_Bq_W changes
        self._force.body_index = BodyIndex(int(body_index))
        self._force.p_BoBq_B = np.zeros(3)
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
        if s == 0.0:  # K0 + 0 (K1 − K0) is K0 itself
            return self._K[0], self._D[0]
        return self._K[0] + s * self._dK, self._D[0] + s * self._dD

    def hand(self, t):
        """The hand's intended ``(p_WH [m], R_WH, V_WH [rad/s, m/s])`` at ``t`` [s]."""
        if self._via is not None:
            dp, Q, V = viapoints.via_point_motion(self._via, t)
            return self._p0 + dp, Q @ self._R0, V
        dx, V = core.hand_motion_of(self._motion, t)
        turned = self._turns and dx[:3].any()
        R = rotation_exp(dx[:3]) @ self._R0 if turned else self._R0
        return self._p0 + dx[3:], R, V

    def _measured(self, context):
        """The handle's ``(p_WE [m], R_WE, V_WE [rad/s, m/s])`` from the plant."""
        if self._reader is None:
            X = self._poses.Eval(context)[self._body_index]
            V = self._velocities.Eval(context)[self._body_index]
        else:
            X, V = self._reader.pose_and_velocity(context)
        return X.translation(), X.rotation().matrix(), V.get_coeffs()

    def _update(self, context, discrete_state):
        t = context.get_time() + self._h
        p_WE, R_WE, V_WE = self._measured(context)
        K, D = self._levels(t)
        p_h, R_h, V_h = self.hand(t)
        F = core.human_wrench(
            K, D, p_h, R_h, V_h, p_WE, R_WE, V_WE, self._max_force, self._max_torque
        )
        discrete_state.set_value(self._F_index, F)
        discrete_state.set_value(self._K_index, K)
        discrete_state.set_value(self._D_index, D)

    def _calc_applied(self, context, output):
        F = context.get_discrete_state(self._F_index).value()
        self._force.F_Bq_W = SpatialForce(F[:3], F[3:])
        output.set_value([self._force])

    def _calc_hand_pose(self, context, output):
        p, R, _ = self.hand(context.get_time())
        output.set_value(RigidTransform(RotationMatrix(R), p))

    def get_applied_force_output_port(self):
        return self._applied

    def get_wrench_output_port(self):
        return self._wrench

    def get_stiffness_output_port(self):
        return self._stiffness


#: Name of the model instance (and its body) that holds the hand's own inertia.
HAND_MODEL_INSTANCE_NAME = "human_hand"

#: Mass [kg] of the hand body when ``hand_mass`` is 0 but ``hand_inertia`` is not (see
#: :data:`drake_admittance.robot.PLACEHOLDER_MASS_KG`).
PLACEHOLDER_MASS_KG = robot.PLACEHOLDER_MASS_KG


def AddHumanHand(plant, params, frame_name: str | None = None):
    """Adds the hand's own inertia to ``plant`` (not finalized): a body ``human_hand`` in its
    own model instance, welded to the handle frame E (the grip), its centre of mass at E,
    with ``params.hand_mass`` [kg] and principal moments ``params.hand_inertia`` [kg·m²]
    about E's axes. Gravity is disabled for it: the human carries the weight of their own
    hand, the robot only feels its inertia.

    Why: :class:`HumanArm` computes its spring-damper from the plant state of the previous
    step (explicitly). Applied to a body without inertia of its own, that is stable only while
    ``h D_h / I < 2`` for the apparent inertia ``I`` it acts on; about the handle axis the arm
    alone has ``I = 2.2e-4 kg·m²`` (link 7 and the handle), so a wrist damping of
    ``1 N·m·s/rad`` at ``h = 1 ms`` flips the sign of joint 7's velocity every step and
    doubles it. A real hand around the handle adds its own ``≈ 2e-3 kg·m²``, and then
    ``h D_h / I ≈ 0.45``. See docs/safety.md.

    The default ``hand_mass`` is 0: the translational impedance ``K_h, D_h`` of the calibrated
    loop was fitted with a massless hand (a 0.4 kg hand raises fig2's peak oscillation
    envelope from 77 to 113 mm/s), and the arm's apparent mass at E is large enough for the
    explicit coupling: ``h D_h μ`` with the largest translational mobility ``μ = 3.5 1/kg``
    (along x at the home pose) is 0.18 for fig2's 50 N·s/m and stays below 2 up to
    ``D_h ≈ 570 N·s/m`` (docs/safety.md). A zero mass with a
    non-zero inertia is realised as :data:`PLACEHOLDER_MASS_KG`.

    Returns the model instance, or None when the hand has neither mass nor inertia (nothing
    is added, the plant is unchanged).

    Args:
        plant: the MultibodyPlant holding the LWR 4+ (before ``Finalize``).
        params: a :class:`drake_admittance.scenario.HumanParams`.
        frame_name: the grip frame (default ``robot.EE_FRAME_NAME``).
    """
    return robot.AddInertiaAtE(
        plant,
        HAND_MODEL_INSTANCE_NAME,
        params.hand_mass,
        params.hand_inertia,
        frame_name=frame_name or robot.EE_FRAME_NAME,
    )
