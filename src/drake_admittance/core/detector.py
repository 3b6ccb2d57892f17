"""Oscillation detection index, eq. (6)–(9).

With the velocity and acceleration bounds ``Ẋ, Ẍ`` of Assumption 1 and the constant
damping-to-inertia ratio ``R_d = M(0)⁻¹ D(0)`` (eq. 8)::

    ė_j = (ẋ̄_j − ẋ_j) / Ẋ_j        ë_j = (ẍ̄_j − ẍ_j) / Ẍ_j      (active j only)   (6), (7)
    ψ = ‖ ë + R_d ė ‖₂              detected = ψ > ε                                (9)

``ẋ̄, ẍ̄`` come from the admittance (reference), ``ẋ, ẍ`` are measured at E. Velocities in
rad/s or m/s, accelerations in rad/s² or m/s², ``R_d`` in 1/s; ψ is dimensionless [1/s²·s²].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from drake_admittance.core import _validate


@dataclass(frozen=True)
class DetectorParams:
    """Constant parameters of the detector.

    Attributes:
        threshold: ``ε`` (dimensionless), > 0.
        velocity_bounds: ``Ẋ`` [rad/s, m/s] (6,), positive.
        acceleration_bounds: ``Ẍ`` [rad/s², m/s²] (6,), positive.
        damping_ratio: diagonal of ``R_d = M(0)⁻¹ D(0)`` [1/s] (6,), positive.
        period: control period ``h`` [s].
        active_dofs: six booleans; inactive DOFs contribute nothing to ψ.
    """

    threshold: float
    velocity_bounds: tuple
    acceleration_bounds: tuple
    damping_ratio: tuple
    period: float = 1e-3
    active_dofs: tuple = (True,) * 6
    velocity_gain: np.ndarray = field(init=False, repr=False, compare=False)
    acceleration_gain: np.ndarray = field(init=False, repr=False, compare=False)
    # (acceleration_gain, velocity_gain) as tuples of Python floats, for the step
    hot_gains: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        s = object.__setattr__
        s(self, "threshold", _validate.scalar("threshold", self.threshold))
        s(self, "velocity_bounds", _validate.vector6("velocity_bounds", self.velocity_bounds))
        s(
            self,
            "acceleration_bounds",
            _validate.vector6("acceleration_bounds", self.acceleration_bounds),
        )
        s(self, "damping_ratio", _validate.vector6("damping_ratio", self.damping_ratio))
        s(self, "period", _validate.scalar("period", self.period))
        s(self, "active_dofs", _validate.bools6("active_dofs", self.active_dofs))
        mask = np.array(self.active_dofs, dtype=float)
        # ψ = ‖ (ẍ̄ − ẍ)/Ẍ + R_d (ẋ̄ − ẋ)/Ẋ ‖ restricted to active DOFs.
        vel_gain = mask * np.array(self.damping_ratio) / np.array(self.velocity_bounds)
        acc_gain = mask / np.array(self.acceleration_bounds)
        for a in (vel_gain, acc_gain):
            a.setflags(write=False)
        s(self, "velocity_gain", vel_gain)
        s(self, "acceleration_gain", acc_gain)
        s(self, "hot_gains", (tuple(acc_gain.tolist()), tuple(vel_gain.tolist())))


def detection_index(
    params: DetectorParams,
    reference_velocity: np.ndarray,
    reference_acceleration: np.ndarray,
    measured_velocity: np.ndarray,
    measured_acceleration: np.ndarray,
) -> tuple[float, bool]:
    """ψ of eq. (9) and the flag ``ψ > ε``.

    Args:
        params: constants.
        reference_velocity: ``ẋ̄`` [rad/s, m/s] (6,), the admittance's velocity.
        reference_acceleration: ``ẍ̄`` [rad/s², m/s²] (6,).
        measured_velocity: ``ẋ`` [rad/s, m/s] (6,), V_WE measured.
        measured_acceleration: ``ẍ`` [rad/s², m/s²] (6,).

    Returns:
        ``(ψ, detected)``.
    """
    # r = Δẍ ⊙ (mask/Ẍ) + Δẋ ⊙ (mask R_d/Ẋ) and ψ = √(Σ r²) on Python floats: the same IEEE
    # operations as numpy's elementwise ones, the sum in order from +0 (not BLAS's fused
    # multiply-adds: see docs/speed.md; the same bits with one active DOF)
    A0, A1, A2, A3, A4, A5 = reference_acceleration.tolist()
    B0, B1, B2, B3, B4, B5 = measured_acceleration.tolist()
    V0, V1, V2, V3, V4, V5 = reference_velocity.tolist()
    W0, W1, W2, W3, W4, W5 = measured_velocity.tolist()
    (a0, a1, a2, a3, a4, a5), (g0, g1, g2, g3, g4, g5) = params.hot_gains
    r0 = (A0 - B0) * a0 + (V0 - W0) * g0
    r1 = (A1 - B1) * a1 + (V1 - W1) * g1
    r2 = (A2 - B2) * a2 + (V2 - W2) * g2
    r3 = (A3 - B3) * a3 + (V3 - W3) * g3
    r4 = (A4 - B4) * a4 + (V4 - W4) * g4
    r5 = (A5 - B5) * a5 + (V5 - W5) * g5
    psi = math.sqrt(0.0 + r0 * r0 + r1 * r1 + r2 * r2 + r3 * r3 + r4 * r4 + r5 * r5)
    return psi, psi > params.threshold
