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
    # h and 1/h as 6-vectors: an array × array product costs ~60 % of a Python-float × array
    # one, and gives the same bits
    h6: np.ndarray = field(init=False, repr=False, compare=False)
    inv_h6: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "period", _validate.scalar("period", self.period))
        object.__setattr__(self, "active_dofs", _validate.bools6("active_dofs", self.active_dofs))
        mask = np.array(self.active_dofs, dtype=float)
        mask.setflags(write=False)
        object.__setattr__(self, "mask", mask)
        object.__setattr__(self, "partial", not all(self.active_dofs))
        object.__setattr__(self, "rotates", any(self.active_dofs[:3]))
        for name, value in (("h6", self.period), ("inv_h6", 1.0 / self.period)):
            a = np.full(6, value)
            a.setflags(write=False)
            object.__setattr__(self, name, a)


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
    th2 = wx * wx + wy * wy + wz * wz
    if th2 < 1e-24:
        # Second-order series; exact to rounding for |w| < 1e-12.
        return np.array((1.0, -wz, wy, wz, 1.0, -wx, -wy, wx, 1.0)).reshape(3, 3)
    th = math.sqrt(th2)
    a = math.sin(th) / th
    b = (1.0 - math.cos(th)) / th2
    bxy, bxz, byz = b * wx * wy, b * wx * wz, b * wy * wz
    ax, ay, az = a * wx, a * wy, a * wz
    return np.array(
        (
            1.0 - b * (wy * wy + wz * wz), bxy - az, bxz + ay,
            bxy + az, 1.0 - b * (wx * wx + wz * wz), byz - ax,
            bxz - ay, byz + ax, 1.0 - b * (wx * wx + wy * wy),
        )
    ).reshape(3, 3)  # fmt: skip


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
    """
    v = state.velocity
    # Few numpy calls, each on whole 6-vectors (~0.3 µs each, allocations as much): in-place
    # arithmetic, constants as arrays, ``.dot`` (the same BLAS call as ``@``, a third of its
    # overhead); every element sees the same operations as eq. (4) written out.
    v_next = inertia * v
    v_next += params.h6 * wrench
    den = params.h6 * damping
    den += inertia
    v_next /= den
    if params.partial:
        v_next *= params.mask
    a_next = v_next - v
    a_next *= params.inv_h6
    # p and R on Python floats (3 numbers: cheaper than numpy calls), the same operations
    h = params.period
    wx, wy, wz, vx, vy, vz = v_next.tolist()
    x, y, z = state.p_WE.tolist()
    p_next = np.array((h * vx + x, h * vy + y, h * vz + z))
    if params.rotates:
        R_next = _rotation_exp(h * wx, h * wy, h * wz).dot(state.R_WE)
    else:
        R_next = state.R_WE
    K_next = 0.5 * float(inertia.dot(v_next * v_next))
    return AdmittanceState(v_next, a_next, p_next, R_next, K_next)
