"""Admittance model, eq. (4): ``M(t) ẍ + D(t) ẋ = F(t)`` with diagonal M, D.

Discretised semi-implicitly in the damping, component-wise (docs/design.md §Admittance)::

    v_{i+1} = (m_i ⊙ v_i + h F_i) ⊘ (m_i + h d_i)     (inactive DOFs: 0)
    a_{i+1} = (v_{i+1} − v_i) / h
    p_{i+1} = p_i + h v_{i+1}[3:6]
    R_{i+1} = exp(h [v_{i+1}[0:3]]×) R_i               (angular velocity in W)
    K_{i+1} = ½ Σ_j m_{i,j} v_{i+1,j}²

The step is passive for any ``h``: ``K_{i+1} − ½ Σ m_i v_i² = h F_i·v_{i+1} − h Σ d_i v_{i+1}²
− ½ Σ m_i (v_{i+1} − v_i)²``. Every 6-vector is rotational part first ``[rx, ry, rz, x, y, z]``;
units rad/s, m/s (velocity), rad/s², m/s² (acceleration), N·m, N (wrench), kg·m², kg (inertia),
N·m·s/rad, N·s/m (damping), J (energy).
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from drake_admittance.core import _validate


@dataclass(frozen=True)
class AdmittanceParams:
    """Constant parameters of the admittance.

    Attributes:
        period: control period ``h`` [s].
        active_dofs: six booleans; an inactive DOF keeps zero velocity and acceleration.
    """

    period: float = 1e-3
    active_dofs: tuple = (True,) * 6
    mask: np.ndarray = field(init=False, repr=False, compare=False)
    partial: bool = field(init=False, repr=False, compare=False)  # some DOF is inactive
    rotates: bool = field(init=False, repr=False, compare=False)  # some rotational DOF active
    # (h, 1/h, partial, rotates, the mask as 6 floats): the step's constants in one lookup
    hot: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "period", _validate.scalar("period", self.period))
        object.__setattr__(self, "active_dofs", _validate.bools6("active_dofs", self.active_dofs))
        mask = np.array(self.active_dofs, dtype=float)
        mask.setflags(write=False)
        object.__setattr__(self, "mask", mask)
        object.__setattr__(self, "partial", not all(self.active_dofs))
        object.__setattr__(self, "rotates", any(self.active_dofs[:3]))
        hot = (self.period, 1.0 / self.period, self.partial, self.rotates, tuple(mask.tolist()))
        object.__setattr__(self, "hot", hot)


class AdmittanceState(NamedTuple):
    """State of the admittance at tick ``i``.

    velocity: ``v_i`` = V_WE reference [rad/s, m/s] (6,); acceleration: ``a_i`` [rad/s², m/s²]
    (6,); p_WE: reference position of E in W [m] (3,); R_WE: reference orientation (3, 3);
    kinetic_energy: ``K_i`` [J].
    """

    velocity: np.ndarray
    acceleration: np.ndarray
    p_WE: np.ndarray
    R_WE: np.ndarray
    kinetic_energy: float


def admittance_initial_state(p_WE=(0.0, 0.0, 0.0), R_WE=None) -> AdmittanceState:
    """``v_0 = a_0 = 0``, ``K_0 = 0`` at the given pose (identity rotation by default)."""
    R = np.eye(3) if R_WE is None else np.array(R_WE, dtype=float).reshape(3, 3)
    return AdmittanceState(np.zeros(6), np.zeros(6), np.array(p_WE, dtype=float), R, 0.0)


def rotation_exp(w: np.ndarray) -> np.ndarray:
    """``exp([w]×)`` for a rotation vector ``w`` [rad] (Rodrigues' formula)."""
    wx, wy, wz = w.tolist()
    return _rotation_exp(wx, wy, wz)


def _rotation_exp(wx: float, wy: float, wz: float) -> np.ndarray:
    return np.array(_rotation_exp_entries(wx, wy, wz)).reshape(3, 3)


def _rotation_exp_entries(wx: float, wy: float, wz: float) -> tuple:
    """The nine entries of ``exp([w]×)``, row by row, as Python floats."""
    xx, yy, zz = wx * wx, wy * wy, wz * wz
    th2 = xx + yy + zz
    if th2 < 1e-24:
        # Second-order series; exact to rounding for |w| < 1e-12.
        return (1.0, -wz, wy, wz, 1.0, -wx, -wy, wx, 1.0)
    th = math.sqrt(th2)
    a = math.sin(th) / th
    b = (1.0 - math.cos(th)) / th2
    bx = b * wx
    bxy, bxz, byz = bx * wy, bx * wz, b * wy * wz
    ax, ay, az = a * wx, a * wy, a * wz
    return (
        1.0 - b * (yy + zz), bxy - az, bxz + ay,
        bxy + az, 1.0 - b * (xx + zz), byz - ax,
        bxz - ay, byz + ax, 1.0 - b * (xx + yy),
    )  # fmt: skip


_new_state = tuple.__new__  # AdmittanceState(...) without the NamedTuple's Python __new__
# Python floats → one float64 array: packed bytes, then a view (np.array of a tuple costs
# ~330 instructions per element to discover its type, this ~60); a bytearray keeps it writable
_pack_plain = struct.Struct("15d").pack  # v (6), a (6), p (3)
_pack_rotating = struct.Struct("24d").pack  # ... and exp(h[ω]×) (9)
_frombuffer = np.frombuffer


def admittance_step(
    params: AdmittanceParams,
    state: AdmittanceState,
    wrench: np.ndarray,
    inertia: np.ndarray,
    damping: np.ndarray,
) -> AdmittanceState:
    """One period of eq. (4); returns the state at tick ``i+1``.

    Args:
        params: constants.
        state: state at tick ``i``.
        wrench: ``F_i``, the human's wrench on the robot at E, in W [N·m, N] (6,).
        inertia: ``m_i`` [kg·m², kg] (6,), positive.
        damping: ``d_i`` [N·m·s/rad, N·s/m] (6,), non-negative.

    The returned velocity, acceleration and position are views of one new array.

    Sums of products (``Σ m v²`` here, and in the tank, detector and adapter) are written out
    in order from +0 on floats: numpy's ``dot`` would call BLAS, which fuses each multiply-add
    (FMA) and so can differ in the last bit when two or more DOFs are non-zero; with one
    active DOF both give the same bits (docs/speed.md).
    """
    # On Python floats: a numpy call on a 6-vector costs as much as ~25 float operations,
    # and IEEE +, −, ×, ÷ give the same bits either way. The rotation's 3×3 product stays
    # numpy's (.dot); the sum Σ m v² is written out (see the docstring).
    h, ih, partial, rotates, factors = params.hot
    v0, v1, v2, v3, v4, v5 = state.velocity.tolist()
    F0, F1, F2, F3, F4, F5 = wrench.tolist()
    m0, m1, m2, m3, m4, m5 = inertia.tolist()
    d0, d1, d2, d3, d4, d5 = damping.tolist()
    n0 = (m0 * v0 + h * F0) / (h * d0 + m0)
    n1 = (m1 * v1 + h * F1) / (h * d1 + m1)
    n2 = (m2 * v2 + h * F2) / (h * d2 + m2)
    n3 = (m3 * v3 + h * F3) / (h * d3 + m3)
    n4 = (m4 * v4 + h * F4) / (h * d4 + m4)
    n5 = (m5 * v5 + h * F5) / (h * d5 + m5)
    if partial:  # × 0.0, not = 0.0: the same bits as the masked array (−0.0 included)
        k0, k1, k2, k3, k4, k5 = factors
        n0, n1, n2, n3, n4, n5 = n0 * k0, n1 * k1, n2 * k2, n3 * k3, n4 * k4, n5 * k5
    x, y, z = state.p_WE.tolist()
    if rotates:
        e0, e1, e2, e3, e4, e5, e6, e7, e8 = _rotation_exp_entries(h * n0, h * n1, h * n2)
        values = _pack_rotating(
            n0, n1, n2, n3, n4, n5,
            (n0 - v0) * ih, (n1 - v1) * ih, (n2 - v2) * ih,
            (n3 - v3) * ih, (n4 - v4) * ih, (n5 - v5) * ih,
            h * n3 + x, h * n4 + y, h * n5 + z,
            e0, e1, e2, e3, e4, e5, e6, e7, e8,
        )  # fmt: skip
        out = _frombuffer(bytearray(values))
        R_next = out[15:24].reshape(3, 3).dot(state.R_WE)
    else:
        values = _pack_plain(
            n0, n1, n2, n3, n4, n5,
            (n0 - v0) * ih, (n1 - v1) * ih, (n2 - v2) * ih,
            (n3 - v3) * ih, (n4 - v4) * ih, (n5 - v5) * ih,
            h * n3 + x, h * n4 + y, h * n5 + z,
        )  # fmt: skip
        out = _frombuffer(bytearray(values))
        R_next = state.R_WE
    v_next = out[0:6]
    # K = ½ Σ m v², summed in order from +0 (see the docstring)
    K_next = 0.5 * (
        0.0 + m0 * (n0 * n0) + m1 * (n1 * n1) + m2 * (n2 * n2)
        + m3 * (n3 * n3) + m4 * (n4 * n4) + m5 * (n5 * n5)
    )  # fmt: skip
    return _new_state(AdmittanceState, (v_next, out[6:12], out[12:15], R_next, K_next))
