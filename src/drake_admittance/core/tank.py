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
    v2 = velocity * velocity
    # ``.dot``: the same BLAS ddot as ``@`` (same bits) with a third of its call overhead
    P_D = float(state.previous_damping.dot(v2))
    dm = inertia - state.previous_inertia
    # γ = 1 where the inertia grows (extraction is always booked), φ elsewhere. ΔK_j > 0
    # exactly where m grows (and v_j ≠ 0), so with φ = 0 only the positive part is booked.
    if not phi:
        np.maximum(dm, 0.0, out=dm)
    booked = 0.5 * float(dm.dot(v2))
    T_next = T + phi * params.period * P_D - booked
    deficit = state.deficit
    if T_next < params.min_energy:
        deficit += params.min_energy - T_next
        T_next = params.min_energy
    # The next state keeps references to ``inertia`` and ``damping``: callers pass fresh arrays.
    return _new_state(TankState, (T_next, deficit, inertia, damping))


_new_state = tuple.__new__  # TankState(...) without the NamedTuple's Python __new__
