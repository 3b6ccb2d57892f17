"""Passivity-preserving inertia/damping adaptation, eq. (20)–(25), with docs/design.md §Adapter's
rule.

On a detection at tick ``i`` the inertia of every DOF rises by ``s_j`` and then decays back by
the forgetting factor ``β`` per period; damping follows with the constant ratio ``R_d``::

    s_j       = min( 2 α_j (T_i − δ) / Ẋ_j², m̄_j )  if detected_i else 0      (eq. 22)
    Δm_{i+1}  = β Δm_i + s                                                (eq. 24)
    m_{i+1}   = m(0) + Δm_{i+1}        d_{i+1} = R_d ⊙ m_{i+1}            (eq. 25)

**Keeping the tank's promise.** The increase ``m_{i+1} − m_i ≤ s`` is booked by the tank one
tick later, at ``v_{i+1}``, as ``½ Σ_j (m_{i+1,j} − m_{i,j}) v_{i+1,j}²``. Eq. (22) pays for it
from ``T_i − δ`` assuming ``|v_{i+1,j}| ≤ Ẋ_j``. Two things break that assumption and the
adapter guards against both:

1. *An earlier increase still unpaid* (detections on consecutive ticks): the tank books the
   previous increase ``m_i − m_{i−1}`` at ``v_i`` in the same tick, so the energy really
   available is ``E_i = T_i − δ − ½ Σ_j max(0, m_{i,j} − m_{i−1,j}) v_{i,j}²``, computed
   exactly from the adapter's own state and the input ``v_i``.
2. *Fast motion* (``|v_j| > Ẋ_j``): the velocity bound used for DOF ``j`` becomes
   ``V_j = κ |v_j|`` with ``κ = VELOCITY_MARGIN = 1.2`` instead of ``Ẋ_j``.

So ``s_j = min(2 α_j E_i⁺ / V_j², m̄_j)`` with ``V_j = Ẋ_j`` if ``|v_j| ≤ Ẋ_j`` else ``κ|v_j|``,
and a relative safety of ``SAFETY = 1e-12`` on ``E_i`` against rounding. When no increase is
unpaid and ``|v_j| ≤ Ẋ_j`` this is eq. (22) to 1e-12.

**The guarantee.** The admittance step is a convex combination,
``v_{i+1} = λ v_i + (1 − λ) F_i / d_i`` with ``λ = 1/(1 + h R_d)``, so
``|v_{i+1,j}| ≤ V_j`` — and the tank never reaches a ``deficit`` — whenever the wrench obeys
``|F_{i,j}| ≤ d_{i,j} Ẋ_j``: the admittance's own steady-state speed stays within the robot's
bound (Assumption 1 read for the admittance). Once ``|v_{i,j}| > Ẋ_j`` the margin ``κ``
tolerates ``|F_j|/d_j`` up to ``Ẋ_j (κ − λ)/(1 − λ)`` (≈ 21 Ẋ_j at h R_d = 0.01), but not on
the tick where ``|v_j|`` crosses ``Ẋ_j`` from below: there eq. (22) applies unchanged
(docs/design.md §Adapter), so a wrench above ``d_j Ẋ_j`` can leave a ``deficit``
(e.g. ``|F| = 1.5 d Ẋ`` with all weight on one DOF and a detection on that tick). The
adapter has no wrench input (docs/design.md §Adapter fixes its ports), so this is the
strongest guarantee it can give; ``deficit`` makes any violation visible.

Inactive DOFs (``active_dofs``, beyond the paper's arguments, default all active) get
``s_j = 0``: the paper's experiments adapt only the DOF they move.
Units: inertia kg·m² or kg, damping N·m·s/rad or N·s/m, energy J, velocity rad/s or m/s.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from drake_admittance.core import _validate

#: ``κ``: velocity bound used when ``|v_j| > Ẋ_j`` is ``κ |v_j|`` (see module docstring).
VELOCITY_MARGIN = 1.2
#: Relative safety on the spendable energy, against floating-point rounding [-].
SAFETY = 1e-12


@dataclass(frozen=True)
class AdapterParams:
    """Constant parameters of the adapter.

    Attributes:
        nominal_inertia: ``m(0)`` [kg·m², kg] (6,), positive.
        nominal_damping: ``d(0)`` [N·m·s/rad, N·s/m] (6,), positive.
        weights: ``α`` (6,), non-negative, summing to 1 (eq. 19).
        velocity_bounds: ``Ẋ`` [rad/s, m/s] (6,), positive.
        max_inertia_step: ``m̄`` [kg·m², kg] (6,), positive (eq. 21).
        forgetting_factor: ``β ∈ (0, 1]`` per period (eq. 24).
        min_energy: tank floor ``δ`` [J], positive.
        period: control period ``h`` [s].
        active_dofs: six booleans; inactive DOFs never adapt.
    """

    nominal_inertia: tuple
    nominal_damping: tuple
    weights: tuple
    velocity_bounds: tuple
    max_inertia_step: tuple
    forgetting_factor: float
    min_energy: float
    period: float = 1e-3
    active_dofs: tuple = (True,) * 6
    m0: np.ndarray = field(init=False, repr=False, compare=False)
    d0: np.ndarray = field(init=False, repr=False, compare=False)
    damping_ratio: np.ndarray = field(init=False, repr=False, compare=False)
    spend_gain: np.ndarray = field(init=False, repr=False, compare=False)
    spend_gain_at_bound: np.ndarray = field(init=False, repr=False, compare=False)
    m_bar: np.ndarray = field(init=False, repr=False, compare=False)
    x_dot_bound: np.ndarray = field(init=False, repr=False, compare=False)
    beta6: np.ndarray = field(init=False, repr=False, compare=False)  # β as a 6-vector

    def __post_init__(self):
        s = object.__setattr__
        V = _validate
        s(self, "nominal_inertia", V.vector6("nominal_inertia", self.nominal_inertia))
        s(self, "nominal_damping", V.vector6("nominal_damping", self.nominal_damping))
        s(self, "weights", V.weights6("weights", self.weights))
        s(self, "velocity_bounds", V.vector6("velocity_bounds", self.velocity_bounds))
        s(self, "max_inertia_step", V.vector6("max_inertia_step", self.max_inertia_step))
        beta = V.forgetting_factor("forgetting_factor", self.forgetting_factor)
        s(self, "forgetting_factor", beta)
        s(self, "min_energy", V.scalar("min_energy", self.min_energy))
        s(self, "period", V.scalar("period", self.period))
        s(self, "active_dofs", V.bools6("active_dofs", self.active_dofs))
        mask = np.array(self.active_dofs, dtype=float)
        m0 = np.array(self.nominal_inertia)
        d0 = np.array(self.nominal_damping)
        Xd = np.array(self.velocity_bounds)
        derived = {
            "m0": m0,
            "d0": d0,
            "damping_ratio": d0 / m0,  # R_d, eq. (8)
            "spend_gain": 2.0 * mask * np.array(self.weights),  # 2 α_j, 0 where inactive
            "spend_gain_at_bound": 2.0 * mask * np.array(self.weights) / (Xd * Xd),  # 2α_j/Ẋ_j²
            "m_bar": np.array(self.max_inertia_step),
            "x_dot_bound": Xd,
            "beta6": np.full(6, beta),
        }
        for k, a in derived.items():
            a.setflags(write=False)
            s(self, k, a)


class AdapterState(NamedTuple):
    """delta_inertia: ``Δm_i``; inertia: ``m_i``; damping: ``d_i``; previous_inertia:
    ``m_{i−1}`` — all (6,), in kg·m²/kg and N·m·s/rad, N·s/m."""

    delta_inertia: np.ndarray
    inertia: np.ndarray
    damping: np.ndarray
    previous_inertia: np.ndarray


def adapter_initial_state(params: AdapterParams) -> AdapterState:
    """``Δm_0 = 0``, ``m_0 = m(0)``, ``d_0 = d(0)``, ``m_{−1} = m(0)``."""
    return AdapterState(np.zeros(6), params.m0.copy(), params.d0.copy(), params.m0.copy())


def inertia_increment(
    params: AdapterParams,
    state: AdapterState,
    detected: bool,
    tank_energy: float,
    velocity: np.ndarray,
) -> np.ndarray:
    """``s`` of eq. (22) with the guards of the module docstring [kg·m², kg] (6,)."""
    if not detected:
        return np.zeros(6)
    return guarded_increment(
        state.inertia,
        state.previous_inertia,
        tank_energy,
        velocity,
        params.min_energy,
        params.x_dot_bound,
        params.m_bar,
        params.spend_gain,
        params.spend_gain_at_bound,
    )


def guarded_increment(
    inertia: np.ndarray,
    previous_inertia: np.ndarray,
    tank_energy: float,
    velocity: np.ndarray,
    min_energy: float,
    x_dot_bound: np.ndarray,
    m_bar: np.ndarray,
    spend_gain: np.ndarray,
    spend_gain_at_bound: np.ndarray | None = None,
) -> np.ndarray:
    """The spend of eq. (22) with this module's guards [kg·m², kg] (6,): the tank energy
    ``T`` [J] above ``δ = min_energy`` [J], less the previous increase not yet booked
    (``½ Σ max(m − m_prev, 0) v²``) and a rounding safety, times ``spend_gain = 2 α`` (0 on
    inactive DOFs) over ``V_j²``, ``V_j = Ẋ_j`` or ``κ|v_j|`` above it, capped by ``m̄``.
    ``spend_gain_at_bound = 2α/Ẋ²`` (precomputed) takes the all-``V = Ẋ`` case in one
    multiplication; None always uses the general formula. The one home of the rule that keeps
    the deficit at 0, for every adapter that pays from the tank."""
    rise = inertia - previous_inertia
    np.maximum(rise, 0.0, out=rise)
    # ``.dot`` is the BLAS call of ``@`` (same bits), a numpy reduction such as ``.any()``
    # costs ~3 elementwise operations: the booleans are tested as a Python list
    unpaid = 0.5 * float(rise.dot(velocity * velocity))
    energy = tank_energy - min_energy - unpaid
    energy -= SAFETY * (abs(tank_energy) + min_energy)
    if energy <= 0.0:
        return np.zeros(6)
    speed = np.abs(velocity)
    fast = speed > x_dot_bound
    if spend_gain_at_bound is not None and True not in fast.tolist():  # eq. (22), V = Ẋ
        s = spend_gain_at_bound * energy
    else:
        bound = np.where(fast, VELOCITY_MARGIN * speed, x_dot_bound)
        s = spend_gain * energy / (bound * bound)
    return np.minimum(s, m_bar, out=s)


def adapter_step(
    params: AdapterParams,
    state: AdapterState,
    detected: bool,
    tank_energy: float,
    velocity: np.ndarray,
) -> AdapterState:
    """One period of eq. (22)–(25); returns the state at tick ``i+1``.

    Args:
        params: constants.
        state: state at tick ``i``.
        detected: the detector's flag at tick ``i``.
        tank_energy: ``T_i`` [J].
        velocity: admittance velocity ``v_i`` [rad/s, m/s] (6,).
    """
    dm = params.beta6 * state.delta_inertia  # β Δm_i, the same bits as β (a float) times it
    if detected:  # else s = 0 and β Δm_i + 0 is β Δm_i (Δm ≥ 0: no −0 to turn into +0)
        dm += inertia_increment(params, state, detected, tank_energy, velocity)
    m = params.m0 + dm
    return AdapterState(dm, m, params.damping_ratio * m, state.inertia)
