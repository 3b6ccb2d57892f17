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

import functools
import logging
import struct
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from drake_admittance.core import _validate

logger = logging.getLogger(__name__)

#: ``κ``: velocity bound used when ``|v_j| > Ẋ_j`` is ``κ |v_j|`` (see module docstring).
VELOCITY_MARGIN = 1.2
#: Relative safety on the spendable energy, against floating-point rounding [-].
SAFETY = 1e-12


@functools.cache
def _warn_unspent_weights(weights: tuple, active_dofs: tuple) -> None:
    """Logs, once per distinct pair, the weights that cannot do what eq. (22) gives them (see
    ``AdapterParams``)."""
    names = _validate.DOF_NAMES
    idle = [f"{names[k]} {w:g}" for k, w in enumerate(weights) if w > 0.0 and not active_dofs[k]]
    if idle:
        logger.warning(
            "weights: %s on inactive DOFs: that share of the tank is never spent", ", ".join(idle)
        )
    starved = [names[k] for k, w in enumerate(weights) if w == 0.0 and active_dofs[k]]
    if starved:
        logger.warning(
            "weights: active DOF(s) %s have weight 0: the paper's adapter never raises their "
            "inertia",
            ", ".join(starved),
        )


@dataclass(frozen=True)
class AdapterParams:
    """Constant parameters of the adapter.

    Attributes:
        nominal_inertia: ``m(0)`` [kg·m², kg] (6,), positive.
        nominal_damping: ``d(0)`` [N·m·s/rad, N·s/m] (6,), positive.
        weights: ``α`` (6,), non-negative, summing to 1 (eq. 19); ``None``: equal weights
            over the active DOFs. A weight on an inactive DOF is budget eq. (22) never spends,
            and an active DOF with weight 0 never adapts: both are logged as warnings.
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
    # the same constants as Python floats, for the steps' float paths:
    # (Ẋ, m̄, 2α, 2α/Ẋ²) and (m(0), R_d), each a tuple of 6
    hot_bounds: tuple = field(init=False, repr=False, compare=False)
    hot_nominal: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        s = object.__setattr__
        V = _validate
        s(self, "nominal_inertia", V.vector6("nominal_inertia", self.nominal_inertia))
        s(self, "nominal_damping", V.vector6("nominal_damping", self.nominal_damping))
        s(self, "velocity_bounds", V.vector6("velocity_bounds", self.velocity_bounds))
        s(self, "max_inertia_step", V.vector6("max_inertia_step", self.max_inertia_step))
        beta = V.forgetting_factor("forgetting_factor", self.forgetting_factor)
        s(self, "forgetting_factor", beta)
        s(self, "min_energy", V.scalar("min_energy", self.min_energy))
        s(self, "period", V.scalar("period", self.period))
        s(self, "active_dofs", V.bools6("active_dofs", self.active_dofs))
        mask = np.array(self.active_dofs, dtype=float)
        if self.weights is None:  # equal over the active DOFs
            s(self, "weights", tuple(float(x) for x in mask / mask.sum()))
        s(self, "weights", V.weights6("weights", self.weights))
        _warn_unspent_weights(self.weights, self.active_dofs)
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
        t = {k: tuple(a.tolist()) for k, a in derived.items()}
        s(self, "hot_bounds",
          (t["x_dot_bound"], t["m_bar"], t["spend_gain"], t["spend_gain_at_bound"]))  # fmt: skip
        s(self, "hot_nominal", (t["m0"], t["damping_ratio"]))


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
    s = _spend(
        state.inertia.tolist(),
        state.previous_inertia.tolist(),
        tank_energy,
        velocity.tolist(),
        params.min_energy,
        params.hot_bounds,
    )
    return np.zeros(6) if s is None else np.array(s)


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
    booking_velocity: np.ndarray | None = None,
) -> np.ndarray:
    """The spend of eq. (22) with this module's guards [kg·m², kg] (6,): the tank energy
    ``T`` [J] above ``δ = min_energy`` [J], less the previous increase not yet booked
    (``½ Σ max(m − m_prev, 0) v²``, at the admittance's ``velocity`` [rad/s, m/s] (6,)) and a
    rounding safety, times ``spend_gain = 2 α`` (0 on inactive DOFs) over ``V_j²``,
    ``V_j = Ẋ_j`` or ``κ|v_j|`` above it, capped by ``m̄``. An adapter that knows the
    velocity at which the tank will book this increase, ``v_{i+1}`` (``booking_velocity``
    (6,): it reads the wrench the admittance integrates), uses ``V_j = max(Ẋ_j, |v_{i+1,j}|)``
    instead: exact, so no wrench can leave a deficit. ``spend_gain_at_bound = 2α/Ẋ²``
    (precomputed) takes the all-``V = Ẋ`` case in one multiplication; None always uses the
    general formula. The one home of the rule that keeps the deficit at 0, for every adapter
    that pays from the tank (computed by :func:`_spend`)."""
    bounds = (
        tuple(x_dot_bound.tolist()),
        tuple(m_bar.tolist()),
        tuple(spend_gain.tolist()),
        None if spend_gain_at_bound is None else tuple(spend_gain_at_bound.tolist()),
    )
    s = _spend(
        inertia.tolist(), previous_inertia.tolist(), tank_energy, velocity.tolist(),
        min_energy, bounds, None if booking_velocity is None else booking_velocity.tolist(),
    )  # fmt: skip
    return np.zeros(6) if s is None else np.array(s)


def _spend(inertia, previous_inertia, tank_energy, velocity, min_energy, bounds, booking=None):
    """:func:`guarded_increment` on Python floats: ``inertia``, ``previous_inertia`` and
    ``velocity`` as 6 floats each, ``bounds = (Ẋ, m̄, 2α, 2α/Ẋ² or None)`` as tuples of 6
    floats, ``booking`` the booking velocity as 6 floats or None (then ``velocity`` with the
    margin ``κ``). Returns the 6 increments as a tuple, or None when nothing can be spent
    (all 0).

    Elementwise on floats (+, −, ×, ÷ and comparisons give the bits numpy's ufuncs would; a
    numpy call on a 6-vector costs ~20 float operations), written out per DOF (a loop or a
    comprehension costs more than the arithmetic); the one sum, the unpaid energy, in order from
    +0 (not BLAS's fused multiply-adds: see docs/speed.md; the same bits with one active
    DOF)."""
    x_dot_bound, m_bar, spend_gain, spend_gain_at_bound = bounds
    m0, m1, m2, m3, m4, m5 = inertia
    p0, p1, p2, p3, p4, p5 = previous_inertia
    v0, v1, v2, v3, v4, v5 = velocity
    r0, r1, r2, r3, r4, r5 = m0 - p0, m1 - p1, m2 - p2, m3 - p3, m4 - p4, m5 - p5
    # ``rise`` = max(m − m_prev, 0), NaN kept like np.maximum. A DOF that did not rise adds
    # exactly 0 to the sum (±0 · v² summed from +0 is +0), so it runs only when some DOF rose
    if r0 <= 0.0 and r1 <= 0.0 and r2 <= 0.0 and r3 <= 0.0 and r4 <= 0.0 and r5 <= 0.0:
        unpaid = 0.0
    else:
        r0, r1, r2 = (r0 if not r0 < 0.0 else 0.0, r1 if not r1 < 0.0 else 0.0,
                      r2 if not r2 < 0.0 else 0.0)  # fmt: skip
        r3, r4, r5 = (r3 if not r3 < 0.0 else 0.0, r4 if not r4 < 0.0 else 0.0,
                      r5 if not r5 < 0.0 else 0.0)  # fmt: skip
        unpaid = 0.5 * (
            0.0 + r0 * (v0 * v0) + r1 * (v1 * v1) + r2 * (v2 * v2)
            + r3 * (v3 * v3) + r4 * (v4 * v4) + r5 * (v5 * v5)
        )  # fmt: skip
    energy = tank_energy - min_energy - unpaid
    energy -= SAFETY * (abs(tank_energy) + min_energy)
    if energy <= 0.0:
        return None
    X0, X1, X2, X3, X4, X5 = x_dot_bound
    k = VELOCITY_MARGIN
    if booking is not None:  # the exact booking velocity: no margin needed
        v0, v1, v2, v3, v4, v5 = booking
        k = 1.0
    # |v_j| > Ẋ_j without abs(): v_j > Ẋ_j or −v_j > Ẋ_j (both False for NaN, like numpy)
    if spend_gain_at_bound is not None and not (
        v0 > X0 or -v0 > X0 or v1 > X1 or -v1 > X1 or v2 > X2 or -v2 > X2
        or v3 > X3 or -v3 > X3 or v4 > X4 or -v4 > X4 or v5 > X5 or -v5 > X5
    ):  # eq. (22), V = Ẋ
        g0, g1, g2, g3, g4, g5 = spend_gain_at_bound
        s0, s1, s2 = g0 * energy, g1 * energy, g2 * energy
        s3, s4, s5 = g3 * energy, g4 * energy, g5 * energy
    else:  # V_j = κ|v_j| where |v_j| > Ẋ_j
        a0, a1, a2, a3, a4, a5 = abs(v0), abs(v1), abs(v2), abs(v3), abs(v4), abs(v5)
        b0 = k * a0 if a0 > X0 else X0
        b1 = k * a1 if a1 > X1 else X1
        b2 = k * a2 if a2 > X2 else X2
        b3 = k * a3 if a3 > X3 else X3
        b4 = k * a4 if a4 > X4 else X4
        b5 = k * a5 if a5 > X5 else X5
        g0, g1, g2, g3, g4, g5 = spend_gain
        s0, s1, s2 = g0 * energy / (b0 * b0), g1 * energy / (b1 * b1), g2 * energy / (b2 * b2)
        s3, s4, s5 = g3 * energy / (b3 * b3), g4 * energy / (b4 * b4), g5 * energy / (b5 * b5)
    # np.minimum(s, m̄): s where s ≤ m̄ or s is NaN, else m̄
    c0, c1, c2, c3, c4, c5 = m_bar
    return (
        s0 if not s0 > c0 else c0, s1 if not s1 > c1 else c1, s2 if not s2 > c2 else c2,
        s3 if not s3 > c3 else c3, s4 if not s4 > c4 else c4, s5 if not s5 > c5 else c5,
    )  # fmt: skip


_new_state = tuple.__new__  # AdapterState(...) without the NamedTuple's Python __new__
# Python floats → float64 arrays as packed bytes (np.array of a tuple costs ~330 instructions
# per element to discover its type, this ~60); a bytearray where the array is returned
_pack18 = struct.Struct("18d").pack
_frombuffer = np.frombuffer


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

    On a detection the returned ``Δm``, ``m``, ``d`` are views of one new array.
    """
    s = None if not detected else _spend(
        state.inertia.tolist(), state.previous_inertia.tolist(), tank_energy,
        velocity.tolist(), params.min_energy, params.hot_bounds,
    )  # fmt: skip
    if s is None:  # no detection, or nothing spendable: s = 0, and β Δm_i + 0 is β Δm_i
        # (Δm ≥ 0: no −0 to turn into +0); β as a 6-vector gives the bits of β (a float) times it
        dm = params.beta6 * state.delta_inertia
        m = params.m0 + dm
        return _new_state(AdapterState, (dm, m, params.damping_ratio * m, state.inertia))
    s0, s1, s2, s3, s4, s5 = s
    beta = params.forgetting_factor
    (M0, M1, M2, M3, M4, M5), (R0, R1, R2, R3, R4, R5) = params.hot_nominal
    q0, q1, q2, q3, q4, q5 = state.delta_inertia.tolist()
    q0, q1, q2 = beta * q0 + s0, beta * q1 + s1, beta * q2 + s2
    q3, q4, q5 = beta * q3 + s3, beta * q4 + s4, beta * q5 + s5
    n0, n1, n2, n3, n4, n5 = M0 + q0, M1 + q1, M2 + q2, M3 + q3, M4 + q4, M5 + q5
    out = _frombuffer(bytearray(_pack18(
        q0, q1, q2, q3, q4, q5, n0, n1, n2, n3, n4, n5,
        R0 * n0, R1 * n1, R2 * n2, R3 * n3, R4 * n4, R5 * n5,
    )))  # fmt: skip
    return _new_state(AdapterState, (out[0:6], out[6:12], out[12:18], state.inertia))
