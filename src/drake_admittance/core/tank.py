"""Energy tank, eq. (12)–(16), discretised as docs/design.md §Tank.

The tank stores the energy the admittance's damping dissipates and pays for inertia
increases. With ``m_{i−1}, d_{i−1}`` the parameters of the previous tick::

    φ_i  = 1 if T_i ≤ T̄ else 0                         (eq. 15)
    P_D  = Σ_j d_{i−1,j} v_{i,j}²                       (power of the step that produced v_i)
    ΔK_j = ½ (m_{i,j} − m_{i−1,j}) v_{i,j}²             (energy an inertia change at v_i creates)
    γ_ij = 1 if m_{i,j} > m_{i−1,j} else φ_i            (eq. 16)
    T_{i+1} = T_i + φ_i h P_D − Σ_j γ_ij ΔK_j

``T`` never falls below ``δ``: an update that would take it below stops at ``δ`` and adds the
uncovered energy to the cumulative ``deficit`` [J], which a correct closed loop keeps at 0.
Energies in J, velocities rad/s or m/s, inertias kg·m² or kg, dampings N·m·s/rad or N·s/m.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from drake_admittance.core import _validate


@dataclass(frozen=True)
class TankParams:
    """Constant parameters of the tank.

    Attributes:
        initial_energy: ``T(0)`` [J], in ``(δ, T̄]``.
        min_energy: ``δ`` [J], > 0.
        max_energy: ``T̄`` [J], > δ.
        period: control period ``h`` [s].
    """

    initial_energy: float
    min_energy: float
    max_energy: float
    period: float = 1e-3

    def __post_init__(self):
        for name in ("initial_energy", "min_energy", "max_energy", "period"):
            object.__setattr__(self, name, _validate.scalar(name, getattr(self, name)))
        if self.min_energy >= self.max_energy:
            raise ValueError(
                f"min_energy: δ must be below max_energy T̄, got δ={self.min_energy} ≥ "
                f"T̄={self.max_energy}"
            )
        if not (self.min_energy < self.initial_energy <= self.max_energy):
            raise ValueError(
                f"initial_energy: must lie in (δ, T̄] = ({self.min_energy}, {self.max_energy}], "
                f"got {self.initial_energy}"
            )


class TankState(NamedTuple):
    """energy: ``T_i`` [J]; deficit: cumulative uncovered energy [J]; previous_inertia,
    previous_damping: ``m_{i−1}, d_{i−1}`` (6,)."""

    energy: float
    deficit: float
    previous_inertia: np.ndarray
    previous_damping: np.ndarray


def tank_initial_state(params: TankParams, inertia0, damping0) -> TankState:
    """``T_0 = T(0)``, no deficit, ``m_{−1} = m_0``, ``d_{−1} = d_0``."""
    return TankState(
        params.initial_energy,
        0.0,
        np.array(inertia0, dtype=float),
        np.array(damping0, dtype=float),
    )


def tank_step(
    params: TankParams,
    state: TankState,
    velocity: np.ndarray,
    inertia: np.ndarray,
    damping: np.ndarray,
) -> TankState:
    """One period of eq. (12); returns the state at tick ``i+1``.

    Args:
        params: constants.
        state: state at tick ``i``.
        velocity: admittance velocity ``v_i`` [rad/s, m/s] (6,).
        inertia: ``m_i`` [kg·m², kg] (6,).
        damping: ``d_i`` [N·m·s/rad, N·s/m] (6,).
    """
    T = state.energy
    phi = 1.0 if T <= params.max_energy else 0.0
    # On Python floats (a numpy call on a 6-vector costs as much as ~25 float operations),
    # the sums written out in order from +0: numpy's ``dot`` would call BLAS, whose fused
    # multiply-adds can differ in the last bit when two or more DOFs move (docs/speed.md)
    v0, v1, v2, v3, v4, v5 = velocity.tolist()
    d0, d1, d2, d3, d4, d5 = state.previous_damping.tolist()
    m0, m1, m2, m3, m4, m5 = inertia.tolist()
    p0, p1, p2, p3, p4, p5 = state.previous_inertia.tolist()
    q0, q1, q2, q3, q4, q5 = v0 * v0, v1 * v1, v2 * v2, v3 * v3, v4 * v4, v5 * v5
    P_D = 0.0 + d0 * q0 + d1 * q1 + d2 * q2 + d3 * q3 + d4 * q4 + d5 * q5
    k0, k1, k2, k3, k4, k5 = m0 - p0, m1 - p1, m2 - p2, m3 - p3, m4 - p4, m5 - p5
    # γ = 1 where the inertia grows (extraction is always booked), φ elsewhere. ΔK_j > 0
    # exactly where m grows (and v_j ≠ 0), so with φ = 0 only the positive part is booked.
    if not phi:
        k0, k1, k2 = (k0 if not k0 < 0.0 else 0.0, k1 if not k1 < 0.0 else 0.0,
                      k2 if not k2 < 0.0 else 0.0)  # fmt: skip
        k3, k4, k5 = (k3 if not k3 < 0.0 else 0.0, k4 if not k4 < 0.0 else 0.0,
                      k5 if not k5 < 0.0 else 0.0)  # fmt: skip
    booked = 0.5 * (0.0 + k0 * q0 + k1 * q1 + k2 * q2 + k3 * q3 + k4 * q4 + k5 * q5)
    T_next = T + phi * params.period * P_D - booked
    deficit = state.deficit
    if T_next < params.min_energy:
        deficit += params.min_energy - T_next
        T_next = params.min_energy
    # The next state keeps references to ``inertia`` and ``damping``: callers pass fresh arrays.
    return _new_state(TankState, (T_next, deficit, inertia, damping))


_new_state = tuple.__new__  # TankState(...) without the NamedTuple's Python __new__
