"""``DlsDifferentialIK``: damped-least-squares differential IK as a discrete Drake LeafSystem."""

from __future__ import annotations

import math

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import LeafSystem

from drake_admittance.core import ik as core
from drake_admittance.systems._common import NonFiniteInputError


class DlsDifferentialIK(LeafSystem):
    """Joint positions ``q̄`` that track a desired end-effector pose ``X_WE_d``, by damped least
    squares (see :mod:`drake_admittance.core.ik` for the step and how the joint position and
    velocity limits are respected).

    A drop-in for ``DifferentialInverseKinematicsIntegrator`` in the closed loop (``robot.ik:
    dls``): same period, same integration ``q_{k+1} = q_k + h q̇`` of its own joint state (not
    the measured one), same pose error ``Δ(X_WE(q_k), X_WE_d)/h`` as the commanded spatial
    velocity, the minimum-norm joint velocity for ``λ → 0`` (what DiffIK's QP returns with no
    joint-centering gain), velocity limits by uniform scaling. It costs one forward kinematics,
    one Jacobian (``CalcJacobianSpatialVelocity`` on a plant context the system keeps as a
    scratch buffer, set from the state before each use) and a 6×6 Cholesky solve per tick,
    instead of a new QP.

    Input ports:
        - ``pose`` (12): ``X_WE_d`` as ``[p_WE (3) [m], R_WE row by row (9)]``, the
          admittance's ``pose_vector`` state output.

    Output ports:
        - ``joint_positions`` (n): ``q̄`` [rad], a state output.

    State: ``[q (n) [rad], limited ticks, first limited time [s], last limited time [s]]``;
    a tick is "limited" when a velocity or position limit changed ``q̇`` (counted for
    :meth:`limit_summary`, one line per run instead of one warning per tick).

    Args:
        plant: a finalized ``MultibodyPlant`` of the robot alone (the control plant).
        frame_E: the end-effector frame of ``plant``.
        period: ``h`` [s].
        q_lower, q_upper: joint position limits [rad].
        v_limit: symmetric joint velocity limits [rad/s].
        damping: ``λ`` (Jacobian units, see :class:`~drake_admittance.core.ik.DlsParams`).
        q0: default joint positions [rad] (settable per context with :meth:`SetPositions`).
    """

    def __init__(self, plant, frame_E, period, q_lower, q_upper, v_limit, damping=0.01, q0=None):
        super().__init__()
        self._params = core.DlsParams(period, tuple(q_lower), tuple(q_upper), tuple(v_limit),
                                      damping)  # fmt: skip
        n = plant.num_positions()
        if len(self._params.q_lower) != n:
            raise ValueError(f"q_lower: the plant has {n} positions, got {len(q_lower)} limits")
        self._plant = plant
        self._frame = frame_E
        self._world = plant.world_frame()
        self._scratch = plant.CreateDefaultContext()  # a buffer, overwritten before every use
        self._zero = np.zeros(3)
        self._n = n
        q0 = np.zeros(n) if q0 is None else np.asarray(q0, dtype=float)
        if q0.shape != (n,) or not np.isfinite(q0).all():
            raise ValueError(f"q0: expected {n} finite joint positions, got {q0}")
        self._pose = self.DeclareVectorInputPort("pose", 12)
        self._q_index = self.DeclareDiscreteState(q0)
        self._limit_index = self.DeclareDiscreteState(np.array([0.0, math.nan, math.nan]))
        self._inv_h = 1.0 / self._params.period
        self.DeclarePeriodicDiscreteUpdateEvent(self._params.period, 0.0, self._update)
        self._q_port = self.DeclareStateOutputPort("joint_positions", self._q_index)

    @property
    def params(self) -> core.DlsParams:
        return self._params

    def SetPositions(self, context, q) -> None:
        """Set the IK's joint positions ``q`` [rad] held in ``context`` (and clear the limit
        count)."""
        context.get_mutable_discrete_state(self._q_index).SetFromVector(q)
        context.get_mutable_discrete_state(self._limit_index).SetFromVector(
            [0.0, math.nan, math.nan]
        )

    def kinematics(self, q):
        """``(p_WE [m], R_WE, J (6×n))`` at ``q`` [rad], from the scratch plant context."""
        plant, ctx = self._plant, self._scratch
        plant.SetPositions(ctx, q)
        # [R | p] in one call: R a view with the layout of rotation().matrix() (Eigen's
        # column-major 3×3), so the pose difference's products are the same
        M = self._frame.CalcPoseInWorld(ctx).GetAsMatrix34()
        J = plant.CalcJacobianSpatialVelocity(
            ctx, JacobianWrtVariable.kV, self._frame, self._zero, self._world, self._world
        )
        return M[:, 3], M[:, :3], J

    def _update(self, context, discrete_state):
        target = self._pose.Eval(context)
        q = context.get_discrete_state(self._q_index).value()
        p_c, R_c, J = self.kinematics(q)
        V = core._pose_difference(p_c, R_c, target[:3], target[3:].reshape(3, 3),
                                  self._inv_h)  # fmt: skip
        v0, v1, v2, v3, v4, v5 = V  # Σ V² (as sum() adds them) finite ⇔ V finite and not huge
        if not math.isfinite(v0 * v0 + v1 * v1 + v2 * v2 + v3 * v3 + v4 * v4 + v5 * v5):
            raise NonFiniteInputError(
                f"{self.get_name() or 'DlsDifferentialIK'}: input port 'pose' is not finite "
                f"at t = {context.get_time():.6f} s: {np.asarray(target).tolist()}"
            )
        q_next, _, flags = core.dls_step(self._params, q, J, np.array(V))
        discrete_state.set_value(self._q_index, q_next)
        if flags:
            lim = discrete_state.get_mutable_value(self._limit_index)
            t = context.get_time()
            if lim[0] == 0.0:
                lim[1] = t
            lim[0] += 1.0
            lim[2] = t

    def limit_summary(self, context) -> dict:
        """``{"ticks", "first_s", "last_s"}``: how many IK ticks a limit changed ``q̇`` on
        and when the first and last were [s] (NaN when none)."""
        n, first, last = context.get_discrete_state(self._limit_index).value()
        return {"ticks": int(n), "first_s": float(first), "last_s": float(last)}

    def get_pose_input_port(self):
        return self._pose

    def get_joint_positions_output_port(self):
        return self._q_port


__all__ = ["DlsDifferentialIK"]
