"""Damped-least-squares differential inverse kinematics (pure numpy/scipy, no pydrake).

One step of the ``dls`` IK of the closed loop (``robot.ik: dls``), the cheap alternative to
Drake's QP-based ``DifferentialInverseKinematicsIntegrator``. Given the joint positions
``q_k`` held by the IK, the pose ``X_WE(q_k)`` and Jacobian ``J(q_k)`` (6×7, the spatial
velocity of ``E`` in ``W``, rotational rows first) and the desired pose ``X_WE_d``:

1. ``V = Δ(X_WE(q_k), X_WE_d) / h`` — the pose difference in ``W`` (rotation: the
   angle-axis vector of ``R_d R_cᵀ`` [rad]; translation ``p_d − p_c`` [m]), as Drake's
   ``ComputePoseDiffInCommonFrame`` and the DiffIK integrator do.
2. ``q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ V`` — damped least squares (the minimum-norm solution for
   ``λ → 0``; ``λ`` keeps it bounded near singularities). A 6×6 Cholesky solve (LAPACK
   ``dposv``, no matrix inverse).
3. **Velocity limits**: if any ``|q̇_i| > q̇_max,i`` the whole ``q̇`` is scaled by
   ``s = min_i q̇_max,i / |q̇_i| < 1``: the direction of motion is kept and the robot moves
   a shorter step, like DiffIK's scaling of ``V``.
4. **Position limits**: each ``q̇_i`` is then clamped to
   ``[(q_lo,i − q_k,i)/h, (q_hi,i − q_k,i)/h]``, so ``q_{k+1} = q_k + h q̇`` never leaves
   ``[q_lo, q_hi]``; a joint at its limit stops there, the others keep their velocity (the
   task-space direction changes on those ticks, which the step reports).

Units: rad, rad/s (joints), m, m/s, rad/s (task), s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg.lapack import dposv

from drake_admittance.core import _validate

#: Flags of :func:`dls_step`'s result: bit 0 the velocity limits scaled ``q̇``, bit 1 a
#: position limit clamped a joint.
VELOCITY_LIMITED = 1
POSITION_LIMITED = 2


@dataclass(frozen=True)
class DlsParams:
    """Constant parameters of the DLS IK.

    Attributes:
        period: IK period ``h`` [s], > 0.
        q_lower, q_upper: joint position limits [rad] (n,), ``q_lower < q_upper``.
        v_limit: symmetric joint velocity limits ``|q̇_i| ≤ v_limit_i`` [rad/s] (n,), > 0.
        damping: ``λ`` ≥ 0, in the Jacobian's units (m/rad for the translational rows,
            rad/rad for the rotational ones); ``λ²`` is added to the diagonal of ``J Jᵀ``.
    """

    period: float
    q_lower: tuple
    q_upper: tuple
    v_limit: tuple
    damping: float = 0.01
    _lo: np.ndarray = field(init=False, repr=False, compare=False)
    _hi: np.ndarray = field(init=False, repr=False, compare=False)
    _v: np.ndarray = field(init=False, repr=False, compare=False)
    _inv_v: np.ndarray = field(init=False, repr=False, compare=False)
    _lam2: float = field(init=False, repr=False, compare=False)
    _lam2_eye: np.ndarray = field(init=False, repr=False, compare=False)  # λ² I (6×6)
    _lo_list: tuple = field(init=False, repr=False, compare=False)  # the limits as floats
    _hi_list: tuple = field(init=False, repr=False, compare=False)
    _inv_v_list: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "period", _validate.scalar("period", self.period))
        set_(self, "damping", _validate.scalar("damping", self.damping, allow_zero=True))
        arrays = {}
        for name in ("q_lower", "q_upper", "v_limit"):
            a = np.asarray(getattr(self, name), dtype=float)
            if a.ndim != 1 or a.size == 0 or not np.isfinite(a).all():
                raise ValueError(f"{name}: expected a non-empty vector of finite numbers, got {a}")
            arrays[name] = a
        lo, hi, v = arrays["q_lower"], arrays["q_upper"], arrays["v_limit"]
        if not lo.shape == hi.shape == v.shape:
            raise ValueError(
                f"q_lower, q_upper, v_limit: need one entry per joint, got sizes "
                f"{lo.size}, {hi.size}, {v.size}"
            )
        if not (lo < hi).all():
            raise ValueError(f"q_lower: must lie below q_upper, got {lo} and {hi}")
        if not (v > 0).all():
            raise ValueError(f"v_limit: must be positive, got {v}")
        for name, a in arrays.items():
            set_(self, name, tuple(float(x) for x in a))
            a.setflags(write=False)
        set_(self, "_lo", lo)
        set_(self, "_hi", hi)
        set_(self, "_v", v)
        inv = 1.0 / v
        inv.setflags(write=False)
        set_(self, "_inv_v", inv)
        set_(self, "_lo_list", tuple(lo.tolist()))
        set_(self, "_hi_list", tuple(hi.tolist()))
        set_(self, "_inv_v_list", tuple(inv.tolist()))
        set_(self, "_lam2", self.damping * self.damping)
        lam2_eye = self._lam2 * np.eye(6)
        lam2_eye.setflags(write=False)
        set_(self, "_lam2_eye", lam2_eye)


def rotation_log(R: np.ndarray) -> np.ndarray:
    """The angle-axis vector ``θ k`` [rad] of a rotation matrix ``R`` (3×3), ``θ ∈ [0, π]``."""
    w = _rotation_log(R.tolist())
    return w if isinstance(w, np.ndarray) else np.array(w)


def _rotation_log(R: list):
    """:func:`rotation_log` of ``R`` given as nested lists: a tuple of 3 floats, or an array
    near ``θ = π``. Python floats: the same operations (and bits) as numpy on 3 elements, at
    a fraction of the call overhead."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R
    c = 0.5 * ((r00 + r11 + r22) - 1.0)
    w0, w1, w2 = r21 - r12, r02 - r20, r10 - r01  # = 2 sin θ k
    if c > 0.999999:  # θ < 1.4e-3 rad: sin θ / θ = 1 − θ²/6 to 3e-7
        return 0.5 * w0, 0.5 * w1, 0.5 * w2
    if c > -0.999:  # away from θ = π: w = 2 sin θ k
        theta = math.acos(c)
        g = 0.5 * theta / math.sin(theta)
        return g * w0, g * w1, g * w2
    # near θ = π: R = c I + (1 − c) k kᵀ + sin θ [k]×, so k from the symmetric part
    M = np.array(R)
    w = np.array((w0, w1, w2))
    theta = math.acos(max(-1.0, c))
    B = (M + M.T) * 0.5 - c * np.eye(3)  # = (1 − c) k kᵀ
    j = int(np.argmax(np.diag(B)))
    k = B[j] / math.sqrt(max(B[j, j], 1e-300))
    k /= np.linalg.norm(k)
    if k @ w < 0:  # the sign comes from the antisymmetric part (2 sin θ k)
        k = -k
    return theta * k


def pose_difference(p_c, R_c, p_d, R_d) -> np.ndarray:
    """``[log(R_d R_cᵀ), p_d − p_c]`` (6,) [rad, m]: the spatial displacement, in ``W``,
    that takes the current pose ``(p_c, R_c)`` to the desired ``(p_d, R_d)``."""
    return np.array(_pose_difference(p_c, R_c, p_d, R_d, 1.0))


def _pose_difference(p_c, R_c, p_d, R_d, scale: float) -> list:
    """``scale`` times :func:`pose_difference`, as a list of 6 floats (``scale = 1`` gives
    the same bits as numpy)."""
    wx, wy, wz = _rotation_log(R_d.dot(R_c.T).tolist())  # .dot: the BLAS call of ``@``
    (xc, yc, zc), (xd, yd, zd) = p_c.tolist(), p_d.tolist()
    if scale == 1.0:
        return [wx, wy, wz, xd - xc, yd - yc, zd - zc]
    return [wx * scale, wy * scale, wz * scale,
            (xd - xc) * scale, (yd - yc) * scale, (zd - zc) * scale]  # fmt: skip


def dls_velocity(params: DlsParams, J: np.ndarray, V: np.ndarray) -> np.ndarray:
    """``Jᵀ (J Jᵀ + λ² I)⁻¹ V`` [rad/s] for ``J`` (6×n) and ``V`` (6) [rad/s, m/s] (a 6-row
    task: the spatial velocity).

    Raises:
        np.linalg.LinAlgError: ``J Jᵀ + λ² I`` is not positive definite (only possible with
            ``λ = 0`` at a singularity).
    """
    A = J.dot(J.T)  # .dot: the BLAS calls of ``@`` (the same bits), less overhead
    A += params._lam2_eye
    _, x, info = dposv(A, V, overwrite_a=1)
    if info != 0:
        raise np.linalg.LinAlgError(
            f"DLS IK: J Jᵀ + λ² I is singular (LAPACK dposv info {info}); use damping > 0"
        )
    return J.T.dot(x)


def dls_step(params: DlsParams, q: np.ndarray, J: np.ndarray, V: np.ndarray):
    """One IK step: ``(q_next [rad], q̇ [rad/s], flags)`` from ``q_k``, ``J(q_k)`` and the
    task velocity ``V`` [rad/s, m/s]; see the module docstring for the limits, and
    :data:`VELOCITY_LIMITED`, :data:`POSITION_LIMITED` for ``flags``."""
    qd = dls_velocity(params, J, V)
    flags = 0
    # the limit tests on Python floats: numpy's reductions (max, any) cost several times an
    # elementwise operation on 7 numbers; the comparisons are the same
    ratio = max(map(float.__mul__, map(abs, qd.tolist()), params._inv_v_list))
    if ratio > 1.0:
        qd *= 1.0 / ratio
        flags |= VELOCITY_LIMITED
    h = params.period
    q_next = q + h * qd
    qs = q_next.tolist()
    if any(map(float.__gt__, qs, params._hi_list)) or any(map(float.__lt__, qs, params._lo_list)):
        np.clip(q_next, params._lo, params._hi, out=q_next)
        qd = (q_next - q) / h
        flags |= POSITION_LIMITED
    return q_next, qd, flags


__all__ = [
    "POSITION_LIMITED",
    "VELOCITY_LIMITED",
    "DlsParams",
    "dls_step",
    "dls_velocity",
    "pose_difference",
    "rotation_log",
]
