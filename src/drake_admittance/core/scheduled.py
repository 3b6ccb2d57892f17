"""The ``scheduled`` strategy: the inertia the arm's estimated stiffness needs, paid from the tank.

An admittance of inertia ``m`` and damping ``d = R_d m`` (eq. 25) behind a position loop,
held by an arm of stiffness ``K_h`` and damping ``D_h``, stays stable above the critical
inertia ``m_c`` that ``drake-admittance identify`` measures once per robot and DOF:
``R_d m_c = T K_h K_p/(K_h + K_p) − s(K_h) D_h`` (the loop's lag ``T``, its own stiffness at
E ``K_p`` in series with the arm's, the measured share ``s`` of the hand's damping that acts
like the admittance's own). This strategy estimates ``K_h`` and ``D_h`` online on every
active DOF and keeps the inertia at ``ρ m_c`` (never below ``m(0)``), so the oscillation a
stiffening arm would start does not start:

    K̂_j, D̂_j  = argmin Σ_k λ^k (F_b − (−K x_b − D ẋ_b))²       (the arm, per DOF)
    m*_j       = clip(ρ m_c,j(K̂_j, D̂_j), m(0)_j, m_max,j)          (the schedule)
    rise:  Δm_j += min(m*_j − m_j, s_j),  s from eq. (22)'s budget with its guards
    fall:  Δm_j −= c_j min(m_j − m*_j, a_r h R_d,j m_j² / |F_j|)     (a return not felt)
    d = R_d ⊙ m                                                      (eq. 25)

``K̂`` enters where ``ρ m_c`` at ``K̂`` less two standard errors exceeds ``m(0)``, and for the
estimator's memory after ψ > ε (the arm stiffened; its changing motion, not noise, then
fills the standard error). While ψ > ε grows past its largest value of the detection where
``K̂`` asks for less than ``ρ m`` (a fit lagging or broken by a fast stiffening), the
oscillation itself says the arm is at least as stiff as the present inertia holds: the
target is lifted to ``max(ρ, ψ/ψ₀) m`` (ψ₀: ψ at the last lift, ε at the first), at most
once per loop lag ``T``, and kept for the detection. A fall is scaled by the fit's
confidence ``c`` (the probe's share of the band motion): the inertia comes back only as far
as the estimate sees the relaxed arm.

**The estimator.** The arm is a spring-damper on the hand's intended motion,
``F = K_h (x_h − x) + D_h (ẋ_h − ẋ)``; the intended motion is slow (below ~2 Hz), so above
the ``estimator_band`` the force answers the end-effector's own motion alone:
``F_b = −K_h x_b − D_h ẋ_b``. The measured velocity is integrated to a displacement, and the
displacement, the velocity and the sensed wrench all pass the same 4th-order Butterworth
high-pass (2nd order leaves enough of a 0.6 Hz, 30 mm voluntary motion to bias ``K̂`` by a
factor 2); the regressors then pass the F/T sensor's own low-pass and delay, so that force and
motion are compared at the same instant. An exponentially weighted least squares with time
constant ``estimator_time`` gives ``K̂, D̂``. A growing oscillation is no problem for the
time-domain fit (a frequency-domain ratio at the peak frequency reads ``K + D σ`` for a
growth rate ``σ``).

**Excitation: the probe.** With nothing moving in the band, the only motion there is the one
the sensor's noise drives through the admittance itself, and the fit then returns the
controller's own impedance (8–30 N/m for a 250 N/m arm), not the arm. A sinusoidal probe of
``probe_amplitude`` [m] (``/ 0.1 m`` rad on a rotational DOF) at ``probe_frequency`` added to
the reference pose (not to the admittance's state: the port's energy accounting is
unchanged) is motion the arm answers and the noise does not drive: with 20 µm at 13 Hz the
fit reads a relaxed 250 N/m arm at 170–340 N/m and sees a stiffening before the loop rings.
At 7 Hz it shook the loop's own mode; 13 Hz lies above it and within the position loop's
bandwidth. ``probe_amplitude`` 0 turns it off.

**A ring: the ring fit.** Where the loop rings, the 20 µm probe drowns (a 2500 N/m arm read
anywhere between −23 000 and 1 400 N/m), but the ring is itself the strongest excitation in
the band: least squares of the high-passed force on the high-passed motion alone
(:func:`ring_fit`, its regressors through the sensor's low-pass and delay, the same memory)
reads that arm at 2000–2600 N/m. It counts where the band velocity's power is more than
twice the probe's and the fit explains more of the band force than it leaves. During a
detection its critical inertia is a target; outside one it holds the present inertia and
raises it only as far as the probe's fit agrees (a relaxing arm's own force step, which no
motion explains, can read as a stiff arm).

**The guarantee.** Every increase goes through
:func:`drake_admittance.core.adapter.guarded_increment` with weights over the DOFs that
climb, at the velocity the tank books it (``v_{i+1}`` from the wrench this block reads), so no
tick spends more than eq. (22) allows and the tank never has a deficit. Decreases free energy
(the tank books them with ``φ``). ψ (eq. 9) is computed and compared against the tuned ε as the
paper's detector: the ``detected`` flag (logged, and counted by the metrics) is that detector's;
the schedule does not use it.

Units: inertia kg·m² or kg, damping N·m·s/rad or N·s/m, stiffness N·m/rad or N/m, energy J,
velocity rad/s or m/s, times s, frequencies Hz; ψ, ε, ρ dimensionless.
"""

from __future__ import annotations

import functools
import math
import struct
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from drake_admittance.core import _validate
from drake_admittance.core.adapter import guarded_increment

#: the quality factor of the estimator's two band-passes at the probe frequency [-]: an 8 Hz
#: ringing of the loop beside a 13 Hz probe passes at a tenth
PROBE_Q = 2.0

#: the least-squares estimator's prior (no probe), in motion [m]: one tick of it, toward
#: K = D = 0
PRIOR_MOTION_M = 1e-6

#: what the law raises (:attr:`ScheduledParams.schedule`)
SCHEDULES = ("inertia", "damping")

#: the grip radius [m] at which a rotational DOF's probe and return limit match the
#: translational ones (the metrics' 0.1 m: ω × 0.1 m is the speed a hand feels)
GRIP_RADIUS_M = 0.1


def butterworth_lowpass2(fc: float, h: float) -> tuple:
    """One biquad ``(b0, b1, b2, a1, a2)`` of a 2nd-order Butterworth low-pass at ``fc`` [Hz]
    for period ``h`` [s] (bilinear transform, pre-warped)."""
    k = math.tan(math.pi * fc * h)
    n = 1.0 / (1.0 + math.sqrt(2.0) * k + k * k)
    return (k * k * n, 2.0 * k * k * n, k * k * n, 2.0 * (k * k - 1.0) * n,
            (1.0 - math.sqrt(2.0) * k + k * k) * n)  # fmt: skip


def resonant_bandpass2(fc: float, q: float, h: float) -> tuple:
    """One biquad ``(b0, b1, b2, a1, a2)`` of a 2nd-order band-pass of unit peak gain at
    ``fc`` [Hz] with quality factor ``q`` for period ``h`` [s] (bilinear, pre-warped)."""
    k = math.tan(math.pi * fc * h)
    n = 1.0 / (1.0 + k / q + k * k)
    return (k / q * n, 0.0, -k / q * n, 2.0 * (k * k - 1.0) * n, (1.0 - k / q + k * k) * n)


def noise_bandwidth(biquads, h: float) -> float:
    """``∫₀^{1/(2h)} |H(f)|² df`` [Hz] of a cascade of biquads ``(b0, b1, b2, a1, a2)``."""
    f = np.linspace(0.0, 0.5 / h, 20001)
    z = np.exp(-2j * np.pi * f * h)
    H = np.ones_like(z)
    for b0, b1, b2, a1, a2 in biquads:
        H *= (b0 + b1 * z + b2 * z * z) / (1.0 + a1 * z + a2 * z * z)
    return float(np.trapezoid(np.abs(H) ** 2, f))


def butterworth_highpass4(fc: float, h: float) -> tuple:
    """Two biquads ``((b0, b1, b2, a1, a2), ...)`` of a 4th-order Butterworth high-pass at
    ``fc`` [Hz] for period ``h`` [s] (bilinear transform, pre-warped), for
    ``y = b0 x + b1 x⁻¹ + b2 x⁻² − a1 y⁻¹ − a2 y⁻²``."""
    k = math.tan(math.pi * fc * h)
    out = []
    for q in (1.0 / (2.0 * math.cos(math.pi / 8)), 1.0 / (2.0 * math.cos(3 * math.pi / 8))):
        n = 1.0 / (1.0 + k / q + k * k)
        out.append((n, -2.0 * n, n, 2.0 * (k * k - 1.0) * n, (1.0 - k / q + k * k) * n))
    return tuple(out)


@dataclass(frozen=True)
class ScheduledParams:
    """Constant parameters of the ``scheduled`` strategy.

    Attributes:
        nominal_inertia: ``m(0)`` [kg·m², kg] (6,), positive.
        nominal_damping: ``d(0)`` [N·m·s/rad, N·s/m] (6,), positive; ``R_d = d(0)/m(0)``.
        velocity_bounds: ``Ẋ`` [rad/s, m/s] (6,), positive (eq. 6 and 22).
        acceleration_bounds: ``Ẍ`` [rad/s², m/s²] (6,), positive (eq. 7).
        max_inertia_step: ``m̄`` [kg·m², kg] (6,), positive: at most this per period (eq. 21).
        min_energy: tank floor ``δ`` [J], positive.
        threshold: ``ε`` of eq. (9), positive (the ``detected`` flag).
        loop_lag: ``T`` [s] (rotational, translational; or one per DOF), positive: the
            position loop's effective lag, from ``drake-admittance identify``.
        max_inertia: ``m_max`` [kg·m², kg] (6,), ≥ ``m(0)``: the schedule's cap.
        period: control period ``h`` [s].
        active_dofs: six booleans; inactive DOFs never adapt and do not enter ψ.
        forgetting_factor: ``β ∈ (0, 1]`` per period (eq. 24): a fall closes ``1 − β`` of
            the gap to the target per period.
        stability_margin: ``ρ`` ≥ 1: the inertia kept, in critical inertias [-].
        estimator_time: the estimator's memory [s], > 0.
        estimator_band: the high-pass below which the hand's own motion lies [Hz], in
            (0, 1/(2h)).
        return_acceleration: ``a_r`` [m/s²], > 0: a fall changes the admittance's steady
            speed ``F/(R_d m)`` by at most this per second (``a_r / 0.1 m`` rad/s² rotational).
        probe_amplitude: the probe's amplitude [m] on the reference pose of each active DOF
            (``/ 0.1 m`` rad rotational), ≥ 0 (0: off).
        probe_frequency: the probe's frequency [Hz], in (0, 1/(2h)).
        sensor_cutoff: the F/T sensor's first-order low-pass [Hz] (0: none), ≥ 0.
        sensor_delay_ticks: the F/T sensor's delay [periods], ≥ 0.
        loop_stiffness: ``K_p`` [N·m/rad, N/m] (rotational, translational; or one per DOF),
            positive: the
            position loop's own stiffness in series with the arm's (inf: none), so that the
            critical inertia is ``(T K K_p/(K + K_p) − s(K) D_h)/R_d``.
        damping_share: (rotational, translational; or one per DOF), each ``(K, s)`` pairs at
            increasing ``K``: the measured share ``s`` of the hand's damping ``D_h`` that acts
            like the admittance's own (linear between the points, constant beyond; empty: 0).
        schedule: what the law raises: ``"inertia"`` (``m`` to ``ρ m_c``, ``d = R_d m``, each
            increase paid from the tank) or ``"damping"`` (``m`` stays ``m(0)``, ``d`` to the
            same ``ρ K̂ T``: the same damping, the same steady speed ``F/d``, nothing asked of
            the tank, since a damping dissipates whatever its value).
    """

    nominal_inertia: tuple
    nominal_damping: tuple
    velocity_bounds: tuple
    acceleration_bounds: tuple
    max_inertia_step: tuple
    min_energy: float
    threshold: float
    loop_lag: tuple
    max_inertia: tuple = (1.0, 1.0, 1.0, 15.0, 15.0, 15.0)
    period: float = 1e-3
    active_dofs: tuple = (True,) * 6
    forgetting_factor: float = 0.995
    stability_margin: float = 1.15
    estimator_time: float = 0.1
    estimator_band: float = 4.0
    return_acceleration: float = 0.15
    probe_amplitude: float = 20e-6
    probe_frequency: float = 13.0
    sensor_cutoff: float = 0.0
    sensor_delay_ticks: int = 0
    schedule: str = "inertia"
    loop_stiffness: tuple = (math.inf, math.inf)
    damping_share: tuple = ((), ())
    m0: np.ndarray = field(init=False, repr=False, compare=False)
    d0: np.ndarray = field(init=False, repr=False, compare=False)
    damping_ratio: np.ndarray = field(init=False, repr=False, compare=False)
    mask: np.ndarray = field(init=False, repr=False, compare=False)
    velocity_gain: np.ndarray = field(init=False, repr=False, compare=False)
    acceleration_gain: np.ndarray = field(init=False, repr=False, compare=False)
    x_dot_bound: np.ndarray = field(init=False, repr=False, compare=False)
    m_bar: np.ndarray = field(init=False, repr=False, compare=False)
    m_max: np.ndarray = field(init=False, repr=False, compare=False)
    critical_gain: np.ndarray = field(init=False, repr=False, compare=False)
    lag: np.ndarray = field(init=False, repr=False, compare=False)  # T per DOF [s]
    series: np.ndarray = field(init=False, repr=False, compare=False)  # 1/K_p per DOF
    share_points: tuple = field(init=False, repr=False, compare=False)  # per DOF (Ks, ss)
    return_gain: np.ndarray = field(init=False, repr=False, compare=False)
    probe: np.ndarray = field(init=False, repr=False, compare=False)
    highpass: tuple = field(init=False, repr=False, compare=False)
    forget: float = field(init=False, repr=False, compare=False)
    sensor_pole: float = field(init=False, repr=False, compare=False)
    prior: tuple = field(init=False, repr=False, compare=False)
    probe_step: float = field(init=False, repr=False, compare=False)
    active: tuple = field(init=False, repr=False, compare=False)  # indices of active DOFs
    instrument_power: float = field(init=False, repr=False, compare=False)
    ring_power: np.ndarray = field(init=False, repr=False, compare=False)
    # the same constants as Python floats, for the tick's float paths (_derive_hot)
    hot_filters: tuple = field(init=False, repr=False, compare=False)
    hot_dof: tuple = field(init=False, repr=False, compare=False)
    hot_critical: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        """Validates every field and derives the per-tick constants.

        long: one validation rule per field, then the derived constants, in one place."""
        s = object.__setattr__
        V = _validate
        for name in ("nominal_inertia", "nominal_damping", "velocity_bounds",
                     "acceleration_bounds", "max_inertia_step", "max_inertia"):  # fmt: skip
            s(self, name, V.vector6(name, getattr(self, name)))
        s(self, "forgetting_factor", V.forgetting_factor("forgetting_factor",
                                                         self.forgetting_factor))  # fmt: skip
        for name in ("min_energy", "threshold", "period", "estimator_time",
                     "return_acceleration"):  # fmt: skip
            s(self, name, V.scalar(name, getattr(self, name)))
        s(self, "probe_amplitude", V.scalar("probe_amplitude", self.probe_amplitude,
                                            allow_zero=True))  # fmt: skip
        s(self, "sensor_cutoff", V.scalar("sensor_cutoff", self.sensor_cutoff, allow_zero=True))
        nyquist = 0.5 / self.period
        for name in ("estimator_band", "probe_frequency"):
            f = V.scalar(name, getattr(self, name))
            if not f < nyquist:
                raise ValueError(f"{name}: must be below 1/(2h) = {nyquist:g} Hz, got {f} Hz")
            s(self, name, f)
        rho = V.scalar("stability_margin", self.stability_margin)
        if not rho >= 1.0:
            raise ValueError(f"stability_margin: ρ must be ≥ 1, got {rho}")
        s(self, "stability_margin", rho)
        lag = tuple(V.scalar("loop_lag", x) for x in self.loop_lag)
        if len(lag) not in (2, 6):
            raise ValueError(f"loop_lag: expected 2 numbers (rotational, translational) or 6 "
                             f"(per DOF), got {self.loop_lag!r}")  # fmt: skip
        s(self, "loop_lag", lag)
        kp = tuple(float(x) for x in self.loop_stiffness)
        if len(kp) not in (2, 6) or not all(x > 0 for x in kp):
            raise ValueError(f"loop_stiffness: expected 2 (rotational, translational) or 6 "
                             f"positive stiffnesses, got {self.loop_stiffness!r}")  # fmt: skip
        s(self, "loop_stiffness", kp)
        shares = tuple(tuple((float(K), float(x)) for K, x in q) for q in self.damping_share)
        if len(shares) not in (2, 6) or any(
                any(b[0] <= a[0] for a, b in zip(q, q[1:], strict=False)) for q in shares):
            raise ValueError(f"damping_share: expected 2 or 6 tuples of (K, s) at increasing "
                             f"K, got {self.damping_share!r}")  # fmt: skip
        s(self, "damping_share", shares)
        n = self.sensor_delay_ticks
        if isinstance(n, bool) or not (isinstance(n, int | np.integer) and n >= 0):
            raise ValueError(f"sensor_delay_ticks: must be an integer ≥ 0, got {n!r}")
        s(self, "active_dofs", V.bools6("active_dofs", self.active_dofs))
        if self.schedule not in SCHEDULES:
            raise ValueError(f"schedule: must be one of {', '.join(SCHEDULES)}, "
                             f"got {self.schedule!r}")  # fmt: skip
        m0, d0 = np.array(self.nominal_inertia), np.array(self.nominal_damping)
        m_max = np.array(self.max_inertia)
        if np.any(m_max < m0):
            raise ValueError(f"max_inertia: every component must be ≥ nominal_inertia "
                             f"{m0.tolist()}, got {m_max.tolist()}")  # fmt: skip
        mask = np.array(self.active_dofs, dtype=float)
        rot = np.arange(6) < 3
        def per_dof(v):  # (rotational, translational) or one per DOF
            return np.array(v, dtype=float) if len(v) == 6 else np.where(rot, v[0], v[1])

        T = per_dof(lag)
        derived = {
            "m0": m0,
            "d0": d0,
            "damping_ratio": d0 / m0,
            "mask": mask,
            "velocity_gain": mask * (d0 / m0) / np.array(self.velocity_bounds),
            "acceleration_gain": mask / np.array(self.acceleration_bounds),
            "x_dot_bound": np.array(self.velocity_bounds),
            "m_bar": np.array(self.max_inertia_step),
            "m_max": m_max,
            # m* = ρ K̂ T / R_d: the critical inertia per unit stiffness, times ρ
            "critical_gain": mask * rho * T / (d0 / m0),
            "lag": T,
            # |Δm| ≤ return_gain m² / |F| per tick: a_r h R_d (a_r / r on rotational DOFs)
            "return_gain": np.where(rot, self.return_acceleration / GRIP_RADIUS_M,
                                    self.return_acceleration) * self.period * (d0 / m0),
            "probe": mask * np.where(rot, self.probe_amplitude / GRIP_RADIUS_M,
                                     self.probe_amplitude),
        }  # fmt: skip
        derived["series"] = 1.0 / per_dof(kp)
        for k, a in derived.items():
            a.setflags(write=False)
            s(self, k, a)
        pts = list(shares) if len(shares) == 6 else [shares[j >= 3] for j in range(6)]
        s(self, "share_points", tuple((np.array([K for K, _ in q] or [1.0]),
                                       np.array([x for _, x in q] or [0.0])) for q in pts))
        high = butterworth_highpass4(self.estimator_band, self.period)
        if self.probe_amplitude > 0.0:  # and two resonant band-passes at the probe
            bp = resonant_bandpass2(self.probe_frequency, PROBE_Q, self.period)
            s(self, "highpass", high + (bp, bp))
        else:
            lowpass = min(2.0 * self.probe_frequency, 0.45 / self.period)
            s(self, "highpass", high + (butterworth_lowpass2(lowpass, self.period),) * 2)
        w_p = 2.0 * math.pi * self.probe_frequency
        prior = np.where(rot, PRIOR_MOTION_M / GRIP_RADIUS_M, PRIOR_MOTION_M) ** 2
        s(self, "prior", (prior, prior * w_p * w_p))
        s(self, "probe_step", w_p * self.period)  # the probe's phase per tick [rad]
        # the ring fit counts above twice the probe's band power: (w_p a_p)² per DOF
        ring = self.probe * self.probe * w_p * w_p
        ring.setflags(write=False)
        s(self, "ring_power", ring)
        s(self, "active", tuple(k for k in range(6) if self.active_dofs[k]))
        lam = math.exp(-self.period / self.estimator_time)
        # Σ λ^{2k} z² ≈ 1 / (2 (1 − λ²)), times 1 / (B h) for the residual's band: the sum of
        # a narrow-band noise of variance σ² has the variance of white noise of density
        # σ² / B, B = ∫ |H|² df the estimator's noise bandwidth [Hz]
        B = noise_bandwidth(self.highpass, self.period)
        s(self, "instrument_power", 1.0 / (2.0 * (1.0 - lam * lam) * B * self.period))
        s(self, "forget", math.exp(-self.period / self.estimator_time))
        pole = math.exp(-2.0 * math.pi * self.sensor_cutoff * self.period)
        s(self, "sensor_pole", pole if self.sensor_cutoff > 0.0 else 0.0)
        self._derive_hot()

    def _derive_hot(self):
        """The constants of the tick's float paths: the arrays above as tuples of Python
        floats (a numpy call on a 6-vector costs as much as ~25 float operations), each
        computed by the same numpy operation the array code did, so the floats give its
        bits."""
        s = object.__setattr__
        f = tuple
        s(self, "hot_filters", f(c for q in self.highpass for c in q))
        # per DOF: ψ's gains, m(0), m_max, m̄, R_d, the return limit's gain, the ring fit's
        # band power and the mask
        s(self, "hot_dof", f(f(a.tolist()) for a in (
            self.acceleration_gain, self.velocity_gain, self.m0, self.m_max, self.m_bar,
            self.damping_ratio, self.return_gain, self.ring_power, self.mask)))  # fmt: skip
        # per DOF, for _critical: T, 1/K_p, ρ/R_d (critical_gain / T: 0 on inactive DOFs) and
        # the share table with its slopes; an inactive DOF's share is 0 (a one-point table)
        gain = (self.critical_gain / self.lag).tolist()
        crit = []
        for j in range(6):
            xs, ys = (self.share_points[j] if self.active_dofs[j] else
                      (np.array([1.0]), np.array([0.0])))  # fmt: skip
            xs, ys = f(xs.tolist()), f(ys.tolist())
            slopes = f((ys[k + 1] - ys[k]) / (xs[k + 1] - xs[k]) for k in range(len(xs) - 1))
            crit.append((float(self.lag[j]), float(self.series[j]), gain[j], xs, ys, slopes))
        s(self, "hot_critical", f(crit))


#: estimator state per DOF: x and the probe's phase, the band-pass states of x, ẋ, F (4 biquads
#: × 2 states × 3 signals), the regressors' sensor low-pass (x, ẋ), the fit's sums (7), the
#: last estimate (K̂, D̂), the residual's mean square and K̂'s standard error; then the time
#: left [s] in which the schedule follows K̂ after ψ > ε, the largest ψ of that detection, the
#: inertia it has lifted the target to [kg·m², kg], the time since that lift [s] and ψ then;
#: then the ring fit's sums (x x, x ẋ, ẋ ẋ, x F, ẋ F, F F of the high-passed signals alone)
#: and its regressors' sensor low-pass (x, ẋ)
_EST_ROWS = 2 + 24 + 2 + 7 + 4 + 5 + 6 + 2

#: rows per tick of the regressors' delay line: the estimator's x, ẋ and the ring fit's
_DELAY_ROWS = 4


class ScheduledState(NamedTuple):
    """State at tick ``i`` (6-vectors; units of :class:`ScheduledParams`):

    delta_inertia ``Δm_i``; inertia ``m_i``; damping ``d_i``; previous_inertia ``m_{i−1}``;
    stiffness ``K̂_i`` and arm_damping ``D̂_i`` (0 on inactive DOFs); confidence: the fit's
    share of the band force it explains, in [0, 1]; target ``m*_i``; psi, detected: ψ and
    ψ > ε of the previous tick's inputs; estimator: ``(_EST_ROWS, 6)`` filter and sum states;
    delay: ``(4 × sensor_delay_ticks, 6)`` the regressors' delay line (oldest first)."""

    delta_inertia: np.ndarray
    inertia: np.ndarray
    damping: np.ndarray
    previous_inertia: np.ndarray
    stiffness: np.ndarray
    arm_damping: np.ndarray
    confidence: np.ndarray
    target: np.ndarray
    psi: float
    detected: bool
    estimator: np.ndarray
    delay: np.ndarray


def scheduled_initial_state(params: ScheduledParams) -> ScheduledState:
    """At rest at ``m(0)``: nothing estimated yet."""
    z = np.zeros(6)
    return ScheduledState(
        z, params.m0.copy(), params.d0.copy(), params.m0.copy(), z.copy(), z.copy(), z.copy(),
        params.m0.copy(), 0.0, False, np.zeros((_EST_ROWS, 6)),
        np.zeros((_DELAY_ROWS * params.sensor_delay_ticks, 6)),
    )  # fmt: skip


def probe_offset(params: ScheduledParams, t: float) -> np.ndarray:
    """The probe on the reference pose at ``t`` [s]: ``[θ (3) rad, p (3) m]`` (6,)."""
    return params.probe * math.sin(2.0 * math.pi * params.probe_frequency * t)


def _biquad(c, x, s1, s2):
    """One transposed direct-form II biquad step on 6-vectors: ``(y, s1', s2')``."""
    b0, b1, b2, a1, a2 = c
    y = b0 * x + s1
    return y, b1 * x - a1 * y + s2, b2 * x - a2 * y


def estimate_step(params: ScheduledParams, est: np.ndarray, delay: np.ndarray,
                  measured_velocity, wrench):  # fmt: skip
    """One period of the stiffness estimator: ``(est', delay', K̂, D̂, confidence)`` from the
    measured ``ẋ_i`` [rad/s, m/s] and the sensed ``F_i`` [N·m, N] (6,) (module docstring).

    With the probe on, an instrumental-variable fit: the force and the motion are projected
    on the probe's own ``sin``/``cos`` (the probe is known and the sensor's noise is not in
    it), so neither the noise the admittance turns into motion nor a force transient that
    does not come from the probe biases ``K̂, D̂``; ``confidence`` is the share of the band
    motion that is the probe's. Without it, least squares on all the band's content
    (``confidence``: the share of the band force it explains)."""
    if params.probe_amplitude > 0.0:
        return _estimate_probe(params, est, delay, measured_velocity, wrench)
    return _estimate_plain(params, est, delay, measured_velocity, wrench)


def _estimate_plain(p: ScheduledParams, est, delay, measured_velocity, wrench):
    """:func:`estimate_step` without the probe: least squares on all of the band, numpy on
    the 6-vectors (the shipped scenarios all run the probe, :func:`_probe_fit`)."""
    e = est.copy()
    x = e[0] + p.period * measured_velocity  # as the discrete plant integrates: x at t_i
    e[0] = x
    # x, ẋ, F stacked (3, 6) through the high-pass and the band around the probe: biquad j
    # keeps its two states for the three signals in rows 2 + 6j … 7 + 6j
    y = np.stack((x, measured_velocity, wrench))
    for j, c in enumerate(p.highpass):
        r = 2 + 6 * j
        y, e[r : r + 3], e[r + 3 : r + 6] = _biquad(c, y, e[r : r + 3], e[r + 3 : r + 6])
    xb, vb, Fb = y
    a = p.sensor_pole  # the regressors through the sensor's low-pass ...
    if a > 0.0:
        e[26] = a * e[26] + (1.0 - a) * xb
        e[27] = a * e[27] + (1.0 - a) * vb
        xb, vb = e[26], e[27]
    d = delay
    if d.shape[0]:  # ... and its delay (the line holds the last sensor_delay_ticks ticks)
        z = np.zeros(6)  # (the ring fit's rows: no ring fit without the probe)
        d, xb, vb = np.vstack([d[_DELAY_ROWS:], xb, vb, z, z]), d[0], d[1]
    lam = p.forget
    px, pv = -xb, -vb  # F_b = K px + D pv
    e[28] = lam * e[28] + px * px
    e[29] = lam * e[29] + px * pv
    e[30] = lam * e[30] + pv * pv
    e[31] = lam * e[31] + px * Fb
    e[32] = lam * e[32] + pv * Fb
    e[33] = lam * e[33] + Fb * Fb
    Rxx, Rxv, Rvv, rx, rv, rFF = e[28], e[29], e[30], e[31], e[32], e[33]
    # a prior of one tick of 1 µm of motion, toward K = D = 0: with nothing in the band (the
    # first ticks) the fit reads no arm instead of dividing noise by noise
    Rxx, Rvv = Rxx + p.prior[0], Rvv + p.prior[1]
    det = Rxx * Rvv - Rxv * Rxv
    ok = (det > 1e-300) & (p.mask > 0)
    safe = np.where(ok, det, 1.0)
    K = np.where(ok, (Rvv * rx - Rxv * rv) / safe, 0.0)
    D = np.where(ok, (Rxx * rv - Rxv * rx) / safe, 0.0)
    explained = K * rx + D * rv  # θᵀ r: the fitted share of Σ λ^k F_b²
    conf = np.where(ok & (rFF > 0.0), np.clip(explained / np.where(rFF > 0, rFF, 1.0), 0, 1), 0)
    return e, d, K, D, conf


# Python floats → float64 arrays as packed bytes (np.array of a list costs ~330 instructions
# per element to discover its type, this ~60); a bytearray where the array is returned
_frombuffer = np.frombuffer


@functools.cache
def _packer(n: int):
    """``struct.Struct(f"{n}d").pack``: ``n`` Python floats → their float64 bytes."""
    return struct.Struct(f"{n}d").pack


_pack_column = _packer(_EST_ROWS)  # one estimator column


def _estimate_probe(p: ScheduledParams, est, delay, measured_velocity, wrench):
    """:func:`estimate_step` with the probe on: :func:`_probe_fit` on the arrays' floats."""
    e, d, K, D, conf, _ = _probe_fit(p, est, delay, measured_velocity.tolist(), wrench.tolist())
    return e, d, np.array(K), np.array(D), np.array(conf)


def _probe_fit(p: ScheduledParams, est, delay, vel, force):
    """The estimator's period with the probe on, on Python floats per active DOF (a numpy
    call on a 6-vector costs as much as ~25 float operations, and this is ~150 of them per
    DOF): ``(est', delay', K̂, D̂, confidence, fits)``, the middle three as lists of 6
    floats (0 on inactive DOFs, whose estimator columns and delay line stand still),
    ``fits[j]`` DOF j's new ``(σ_K, ring fit sums)``: its estimator rows 38 and 44–49 as 7
    floats (None where inactive). ``vel``: the measured ``ẋ_i`` [rad/s, m/s], ``force``: the
    sensed ``F_i`` [N·m, N], 6 floats each.

    The sums project the band force and motion on the probe's ``sin``/``cos``; ``K̂, D̂``
    solve the 2×2 system. A response at the probe's frequency alone has ``det = |A₁| |A₂|``;
    far below it, other motion beats with the probe in the sums and the last estimate is
    kept. ``K̂``'s standard error is ``σ_r [A⁻¹ S A⁻ᵀ]₁₁^½``, ``σ_r²`` the a-priori
    residual's mean square (what the probe's answer does not explain) and ``S`` the
    instrument's power over the residual's band.

    long: a column's 52 states are read into locals (``s<row>``) and written back as packed
    bytes, the four biquads written out for x, ẋ and F (list reads and writes and a loop
    over the biquads cost half the tick), each operation the array code's in its order."""
    n = delay.shape[0] // _DELAY_ROWS
    h, lam, a, ip = p.period, p.forget, p.sensor_pole, p.instrument_power
    a_, lam_ = 1.0 - a, 1.0 - lam
    (b0, b1, b2, a1, a2, c0, c1, c2, g1, g2,
     q0, q1, q2, r1, r2, u0, u1, u2, w1, w2) = p.hot_filters  # fmt: skip
    phase = float(est[1, 0])
    z1, z2 = math.sin(phase), math.cos(phase)
    s1 = (phase + p.probe_step) % (2.0 * math.pi)  # the probe's phase at the next tick
    K6, D6, C6 = [0.0] * 6, [0.0] * 6, [0.0] * 6
    fits = [None] * 6
    e = est.copy()
    e[1] = s1
    d = delay.copy()
    pack_line = _packer(_DELAY_ROWS * n)
    for j in p.active:
        (x0, _, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13, s14, s15, s16, s17,
         s18, s19, s20, s21, s22, s23, s24, s25, s26, s27, A11, A12, A21, A22, B1, B2, P,
         K, D, R, S, s39, s40, s41, s42, s43, s44, s45, s46, s47, s48, s49, s50,
         s51) = e[:, j].tolist()  # fmt: skip
        v, F = vel[j], force[j]
        x0 = x0 + h * v
        # the high-pass's first biquad (rows 2–4 its first state of x, ẋ, F, 5–7 its second)
        x = b0 * x0 + s2
        s2 = b1 * x0 - a1 * x + s5
        s5 = b2 * x0 - a2 * x
        y = b0 * v + s3
        s3 = b1 * v - a1 * y + s6
        s6 = b2 * v - a2 * y
        v = y
        y = b0 * F + s4
        s4 = b1 * F - a1 * y + s7
        s7 = b2 * F - a2 * y
        F = y
        # its second (rows 8–13): the high-passed signals, the ring fit's
        xh = c0 * x + s8
        s8 = c1 * x - g1 * xh + s11
        s11 = c2 * x - g2 * xh
        vh = c0 * v + s9
        s9 = c1 * v - g1 * vh + s12
        s12 = c2 * v - g2 * vh
        Fh = c0 * F + s10
        s10 = c1 * F - g1 * Fh + s13
        s13 = c2 * F - g2 * Fh
        # the two band-passes at the probe (rows 14–19 and 20–25)
        x = q0 * xh + s14
        s14 = q1 * xh - r1 * x + s17
        s17 = q2 * xh - r2 * x
        v = q0 * vh + s15
        s15 = q1 * vh - r1 * v + s18
        s18 = q2 * vh - r2 * v
        F = q0 * Fh + s16
        s16 = q1 * Fh - r1 * F + s19
        s19 = q2 * Fh - r2 * F
        xb = u0 * x + s20
        s20 = u1 * x - w1 * xb + s23
        s23 = u2 * x - w2 * xb
        vb = u0 * v + s21
        s21 = u1 * v - w1 * vb + s24
        s24 = u2 * v - w2 * vb
        Fb = u0 * F + s22
        s22 = u1 * F - w1 * Fb + s25
        s25 = u2 * F - w2 * Fb
        if a > 0.0:  # the regressors through the sensor's low-pass ...
            xb = s26 = a * s26 + a_ * xb
            vb = s27 = a * s27 + a_ * vb
            x = s50 = a * s50 + a_ * xh
            v = s51 = a * s51 + a_ * vh
        else:
            x, v = xh, vh
        if n:  # ... and its delay (the line holds the last sensor_delay_ticks ticks)
            line = d[:, j].tolist()
            d[:, j] = _frombuffer(pack_line(*line[_DELAY_ROWS:], xb, vb, x, v))
            xb, vb, x, v = line[0], line[1], line[2], line[3]
        s44 = lam * s44 + x * x  # the ring fit's sums
        s45 = lam * s45 + x * v
        s46 = lam * s46 + v * v
        s47 = lam * s47 - x * Fh
        s48 = lam * s48 - v * Fh
        s49 = lam * s49 + Fh * Fh
        px, pv = -xb, -vb
        A11 = lam * A11 + z1 * px
        A12 = lam * A12 + z1 * pv
        A21 = lam * A21 + z2 * px
        A22 = lam * A22 + z2 * pv
        B1 = lam * B1 + z1 * Fb
        B2 = lam * B2 + z2 * Fb
        P = lam * P + px * px
        res = Fb - (K * px + D * pv)
        R = lam * R + lam_ * res * res
        det = A11 * A22 - A12 * A21
        coherent = 2.0 * lam_ * (A11 * A11 + A21 * A21)
        if P > 0.0:  # min(max(coherent / P, 0), 1), NaN kept
            c = coherent / P
            C6[j] = 0.0 if c < 0.0 else (1.0 if c > 1.0 else c)
        scale = math.hypot(A11, A21) * math.hypot(A12, A22)
        if det > 0.5 * scale and scale > 0.0:
            K = (A22 * B1 - A12 * B2) / det
            D = (A11 * B2 - A21 * B1) / det
            S = math.sqrt(R * (A22 * A22 + A12 * A12) * ip) / abs(det)
        e[:, j] = _frombuffer(_pack_column(
            x0, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13, s14, s15, s16, s17,
            s18, s19, s20, s21, s22, s23, s24, s25, s26, s27, A11, A12, A21, A22, B1, B2, P,
            K, D, R, S, s39, s40, s41, s42, s43, s44, s45, s46, s47, s48, s49, s50,
            s51))  # fmt: skip
        K6[j], D6[j] = K, D
        fits[j] = (S, s44, s45, s46, s47, s48, s49)
    return e, d, K6, D6, C6, fits


def _critical(c: tuple, K: float, D: float) -> float:
    """:func:`critical_inertia` of one DOF on floats [kg·m², kg]: stiffness ``K`` [N·m/rad,
    N/m] and damping ``D`` [N·m·s/rad, N·s/m], ``c`` the DOF's
    :attr:`ScheduledParams.hot_critical` entry; ``np.interp``'s rules and formula for the
    share, numpy's ``maximum`` (NaN kept) for the clamps."""
    lag, series, gain, xs, ys, slopes = c
    if K < 0.0:
        K = 0.0
    if not K > xs[0]:  # at or below the table (NaN: np.interp's NaN, or a one-point table's)
        share = ys[0] if K == K or len(xs) == 1 else K
    elif not K < xs[-1]:
        share = ys[-1]
    else:
        k = 1
        while not K < xs[k]:
            k += 1
        k -= 1  # xs[k] < K < xs[k + 1], or K on xs[k]
        if K == xs[k]:
            share = ys[k]
        else:
            share = slopes[k] * (K - xs[k]) + ys[k]
            if share != share:  # np.interp: a NaN one way, try the other
                share = slopes[k] * (K - xs[k + 1]) + ys[k + 1]
                if share != share and ys[k] == ys[k + 1]:
                    share = ys[k]
    if D < 0.0:
        D = 0.0
    need = lag * K / (1.0 + K * series) - share * D
    return gain * (need if not need < 0.0 else 0.0)


def critical_inertia(p: ScheduledParams, K, D) -> np.ndarray:
    """``ρ m_c`` [kg·m², kg] (6,), 0 on inactive DOFs: the law's inertia for an arm of
    stiffness ``K`` [N·m/rad, N/m] (6,, negative read as 0) and damping ``D`` [N·m·s/rad,
    N·s/m] (6,, negative read as 0), ``ρ max(T K K_p/(K + K_p) − s(K) D, 0)/R_d`` (the share
    ``s`` linear between the measured points, constant beyond)."""
    K, D = np.asarray(K, dtype=float).tolist(), np.asarray(D, dtype=float).tolist()
    return np.array([_critical(c, k, d) for c, k, d in zip(p.hot_critical, K, D, strict=True)])


def _ring_dof(power: float, lam1: float, Rxx, Rxv, Rvv, rx, rv, rFF):
    """:func:`ring_fit` of one DOF on floats from its six sums: ``(K_r, D_r)``, or None where
    it does not count (``power`` its band power, ``lam1 = 1 − λ``)."""
    if not (power > 0.0 and lam1 * Rvv > power):  # no excitation (most ticks)
        return None
    det = Rxx * Rvv - Rxv * Rxv
    if det > 0.0:
        K = (Rvv * rx - Rxv * rv) / det
        D = (Rxx * rv - Rxv * rx) / det
        if K * rx + D * rv > 0.5 * rFF:
            return K, D
    return None


def _ring_inertia(c: tuple, band: float, lam1: float, fit) -> float:
    """``ρ m_c`` [kg·m², kg] at the ring fit's reading of one DOF (``c``, ``band``: its
    :attr:`ScheduledParams.hot_critical` entry and ring power; ``fit``: its
    :func:`_probe_fit` entry), 0 where the fit does not count (the array code's ``ρ m_c`` at
    ``K = D = 0``, which is 0)."""
    ring = _ring_dof(band, lam1, *fit[1:])
    return 0.0 if ring is None else _critical(c, ring[0], ring[1])


def ring_fit(p: ScheduledParams, est: np.ndarray):
    """The ring fit: ``(K_r, D_r)`` [N·m/rad, N/m; N·m·s/rad, N·s/m] (6,) where the band
    holds motion the probe cannot explain, 0 elsewhere.

    Least squares of the high-passed force on the high-passed motion alone (no band-pass at
    the probe), from the sums :func:`estimate_step` keeps: where the loop rings, the ring is
    the strongest excitation there is, and the arm's force answers it (a 2500 N/m arm read at
    2000–2600 N/m while the probe's fit, drowned, says nothing). It counts where the band
    velocity's power is more than twice the probe's own (``(2π f_p a_p)²/2``): then at least
    half of the band motion is not the probe, and the fit has more to go on than the noise
    the admittance turns into motion; and where the fit explains more of the band force than
    it leaves (a stiffness ramp's own force step, which no motion explains, does not count).
    The regressors pass the sensor's low-pass and delay, as the probe fit's do."""
    K, D = [0.0] * 6, [0.0] * 6
    sums, power, lam1 = est[44:50].T.tolist(), p.ring_power.tolist(), 1.0 - p.forget
    for j in range(6):
        fit = _ring_dof(power[j], lam1, *sums[j])
        if fit is not None:
            K[j], D[j] = fit
    return np.array(K), np.array(D)


def _lift(p: ScheduledParams, est: np.ndarray, fresh: bool, psi: float, law, m) -> np.ndarray:
    """During a detection (``fresh``: its first tick), the target's floor [kg·m², kg] (6,);
    updates ``est`` rows 40–43 in place (they mean something only during a detection).

    The detection's largest ψ so far: a larger one means the oscillation still grows, so the
    loop is past its limit and the arm at least as stiff as the one the present inertia
    ``m`` holds. Where ``K̂`` says less (a fit lagging or broken by a fast change: its
    target is below ρ m), it contradicts the oscillation: the floor is then lifted, at most
    once per loop lag T (the time the loop takes to show what the last lift did), to ρ m or
    by as much as the oscillation grew since the last lift (ψ over ψ then; over ε at the
    first), and kept for the detection."""
    peak = 0.0 if fresh else float(est[40, 0])
    grows = psi > p.threshold and psi > peak
    est[40] = max(peak, psi)
    since = p.lag if fresh else est[42] + p.period  # a first lift needs no wait
    base = np.full(6, p.threshold) if fresh else est[43]  # ψ at the last lift
    short = law < p.stability_margin * m  # K̂ holds no more than m does
    lift = grows & short & (since >= p.lag - 0.5 * p.period) & (p.mask > 0)
    kept = np.zeros(6) if fresh else est[41]
    rise = np.maximum(p.stability_margin, psi / base) * m
    floor = np.where(lift, np.maximum(rise, kept), kept)
    est[41], est[42], est[43] = floor, np.where(lift, 0.0, since), np.where(lift, psi, base)
    return floor


_new_state = tuple.__new__  # ScheduledState(...) without the NamedTuple's Python __new__
_pack42 = _packer(42)  # Δm, m, d, K̂, D̂, confidence, m*
_pack48 = _packer(48)  # ... and m_{i−1} = m(0) (schedule: damping)


def scheduled_step(
    params: ScheduledParams,
    state: ScheduledState,
    reference_velocity: np.ndarray,
    reference_acceleration: np.ndarray,
    measured_velocity: np.ndarray,
    measured_acceleration: np.ndarray,
    tank_energy: float,
    wrench: np.ndarray,
    admittance_velocity: np.ndarray | None = None,
) -> ScheduledState:
    """One period; returns the state at tick ``i+1`` (see the module docstring).

    Args:
        params: constants.
        state: state at tick ``i``.
        reference_velocity, reference_acceleration: the admittance's ``v_i, a_i`` [rad/s,
            m/s; rad/s², m/s²] (6,) for ψ (delayed to the measurement's instant, if it is).
        measured_velocity, measured_acceleration: ``ẋ_i, ẍ_i`` at E (6,).
        tank_energy: ``T_i`` [J].
        wrench: the sensed ``F_i`` [N·m, N] (6,) the admittance integrates.
        admittance_velocity: the admittance's own ``v_i`` (None: ``reference_velocity``).

    On Python floats per DOF (docs/speed.md), each operation the array code's in its order;
    ψ's sum of squares in order from +0 over the active DOFs (the inactive ones' gains are
    0). The returned ``Δm, m, d, K̂, D̂``, confidence and target are views of one new array.

    long: ψ, the estimator's call, the law per active DOF, then the fall and rise per DOF,
    sharing the floats they read."""
    p = params
    vel, force = measured_velocity.tolist(), wrench.tolist()
    rv, ra, ma = (reference_velocity.tolist(), reference_acceleration.tolist(),
                  measured_acceleration.tolist())  # fmt: skip
    ag, vg, m0, m_max, m_bar, ratio, rg, power, mask = p.hot_dof
    sq = 0.0
    for j in p.active:
        r = ag[j] * (ra[j] - ma[j]) + vg[j] * (rv[j] - vel[j])
        sq += r * r
    psi = math.sqrt(sq)
    probe = p.probe_amplitude > 0.0
    if probe:
        est, delay, K, D, conf, fits = _probe_fit(p, state.estimator, state.delay, vel, force)
    else:
        est, delay, Ka, Da, Ca = _estimate_plain(p, state.estimator, state.delay,
                                                 measured_velocity, wrench)  # fmt: skip
        K, D, conf = Ka.tolist(), Da.tolist(), Ca.tolist()
    by_damping = p.schedule == "damping"
    dm = state.delta_inertia.tolist()
    # the law's inertia m (with "damping": d / R_d, the inertia whose d = R_d m it keeps)
    m = [a + b for a, b in zip(m0, dm, strict=True)] if by_damping else state.inertia.tolist()
    # the schedule follows K̂ where the arm is stiffer than m(0) holds by two standard errors
    # of K̂ (the noise of a relaxed arm's estimate makes the robot no heavier), and for the
    # estimator's memory after ψ > ε (the paper's detector: the arm stiffened, and the
    # residual of its changing motion, not noise, then fills K̂'s standard error)
    was = float(est[39, 0])  # the trust left at the tick before
    trust = p.estimator_time if psi > p.threshold else max(was - p.period, 0.0)
    est[39] = trust
    # where a ring fills the band, the ring fit's reading (0 elsewhere): during a detection
    # the target; outside one (a relaxing arm's own force step can read as a stiff arm) it
    # holds what is there, and raises only as far as the probe's fit agrees
    law, ring, floor = [0.0] * 6, [0.0] * 6, [0.0] * 6
    lam1 = 1.0 - p.forget
    for j in p.active:
        c = p.hot_critical[j]
        law_j = law[j] = _critical(c, K[j], D[j])
        if probe:
            fit = fits[j]
            ring[j] = _ring_inertia(c, power[j], lam1, fit)
        if trust <= 0.0:  # np.minimum(ring, np.maximum(m, law)), NaN kept
            cap = m[j] if m[j] >= law_j or m[j] != m[j] else law_j
            r = ring[j]
            floor[j] = ring[j] = r if r <= cap or r != r else cap
            # outside a detection K̂ counts where ρ m_c at K̂ less 2 σ exceeds m(0); a law at
            # or below m(0) (a relaxed arm) gives the target m(0) whether it counts or not
            if probe and not law_j <= m0[j]:
                sure = _critical(c, K[j] - 2.0 * fit[0], D[j]) > m0[j]
                law[j] = law_j if sure else 0.0
    if trust > 0.0:
        top = np.maximum(np.array(law), np.array(ring))
        floor = _lift(p, est, was <= 0.0, psi, top, np.array(m)).tolist()
    # fall: toward the target by the forgetting factor β (eq. 24), the admittance's steady
    # speed F/(R_d m) changing slowly, and only as far as the estimator sees the arm: times
    # its confidence (the probe's share of the band motion), ~1 on a calm arm, ~0 while
    # another motion (an oscillation) fills the band and the estimate says nothing
    beta1 = 1.0 - p.forgetting_factor
    target, held, want = list(m0), dm, [0.0] * 6  # (held: dm's list, ours to change)
    for j in range(6):  # np.maximum / np.minimum / np.clip with NaN kept, as conditionals
        if not mask[j] and floor[j] == 0.0 and m[j] == m0[j] and dm[j] == 0.0:
            continue  # an inactive DOF at rest: target m(0), nothing falls or rises
        f, r, x = floor[j], ring[j], law[j]
        t = f if f >= r or f != f else r
        t = x if x >= t or x != x else t
        t = target[j] = m0[j] if t < m0[j] else (m_max[j] if t > m_max[j] else t)
        mj = m[j]
        g = mj - t
        if g > 0.0:  # (else 0 or NaN, which the limit ≥ 0 leaves as it is)
            F = abs(force[j])
            limit = rg[j] * mj * mj / F if F > 0.0 else math.inf
            g = beta1 * g
            g = g if g <= limit else limit
        else:
            g = beta1 * (g if g >= 0.0 or g != g else 0.0)
        if probe:
            g = g * conf[j]
        h = held[j] = dm[j] - g
        w = t - (m0[j] + h)
        want[j] = (w if w >= 0.0 or w != w else 0.0) * mask[j]
    # rise: toward the target within eq. (22)'s budget, booked at v_{i+1}; a damping
    # asks nothing of the tank: at most m̄ R_d per tick
    if by_damping:
        for j in range(6):
            w, b = want[j], m_bar[j]
            held[j] += w if w <= b or w != w else b
    elif any(want):  # (nothing rises on most ticks: the budget's arrays only when one does)
        mv = state.inertia
        v = reference_velocity if admittance_velocity is None else admittance_velocity
        wa = np.array(want)
        weights = wa / float(wa.sum())
        v_next = p.mask * (mv * v + p.period * wrench) / (mv + p.period * state.damping)
        budget = guarded_increment(
            mv, state.previous_inertia, tank_energy, v, p.min_energy, p.x_dot_bound, p.m_bar,
            2.0 * p.mask * weights, booking_velocity=v_next,
        )  # fmt: skip
        held = (np.array(held) + np.minimum(wa, budget)).tolist()
    # m = m(0) + Δm, d = R_d m, written out (a comprehension costs more than the arithmetic)
    h0, h1, h2, h3, h4, h5 = held
    M0, M1, M2, M3, M4, M5 = m0
    n0, n1, n2, n3, n4, n5 = M0 + h0, M1 + h1, M2 + h2, M3 + h3, M4 + h4, M5 + h5
    R0, R1, R2, R3, R4, R5 = ratio
    d0, d1, d2, d3, d4, d5 = R0 * n0, R1 * n1, R2 * n2, R3 * n3, R4 * n4, R5 * n5
    if by_damping:
        out = _frombuffer(bytearray(_pack48(
            h0, h1, h2, h3, h4, h5, M0, M1, M2, M3, M4, M5, d0, d1, d2, d3, d4, d5,
            M0, M1, M2, M3, M4, M5, *K, *D, *conf, *target)))  # fmt: skip
        inertia, previous, rest = out[6:12], out[18:24], out[24:]
    else:
        out = _frombuffer(bytearray(_pack42(
            h0, h1, h2, h3, h4, h5, n0, n1, n2, n3, n4, n5, d0, d1, d2, d3, d4, d5,
            *K, *D, *conf, *target)))  # fmt: skip
        inertia, previous, rest = out[6:12], state.inertia, out[18:]
    return _new_state(ScheduledState, (
        out[0:6], inertia, out[12:18], previous, rest[0:6], rest[6:12], rest[12:18],
        rest[18:24], psi, psi > p.threshold, est, delay,
    ))  # fmt: skip


#: rows of the estimator that are its filters (the integrated x, the probe's phase, the
#: band-passes, the regressors' sensor low-passes: rows 0–27 and 50–51); the others are the
#: fits' sums, their estimates and the schedule's timers
_FILTER_ROWS = np.r_[0:28, 50:52]


def filters_only(held: ScheduledState, stepped: ScheduledState) -> ScheduledState:
    """The state after a tick whose decisions wait (a late status): ``held``'s ``m, d, Δm``,
    target, estimate, the fit's sums and the timers, with ``stepped``'s filters (estimator
    rows 0–27 and the ring fit's sensor low-pass, rows 50–51: the integrated displacement,
    the probe's phase, the band-passes and the sensor low-passes) and delay line, and its ψ:
    the filters keep running on the measurement (the first tick after the wait sees no jump
    in their input), while the fit that the schedule reads does not take in the late ticks
    (the motion a late command causes is not the arm's answer to the probe). The analogue of
    the ``robust`` strategy's wait."""
    est = held.estimator.copy()
    est[_FILTER_ROWS] = stepped.estimator[_FILTER_ROWS]
    return held._replace(estimator=est, delay=stepped.delay, psi=stepped.psi)


#: length of :func:`scheduled_to_vector`'s vector without the delay line (24 more per tick)
VECTOR_SIZE = 8 * 6 + 2 + _EST_ROWS * 6


def scheduled_vector_size(params: ScheduledParams) -> int:
    """Length of :func:`scheduled_to_vector`'s vector for ``params``."""
    return VECTOR_SIZE + 6 * _DELAY_ROWS * params.sensor_delay_ticks


def scheduled_to_vector(s: ScheduledState, x: np.ndarray) -> None:
    """Write ``s`` into ``x`` (:func:`scheduled_vector_size` floats): ``[Δm m d m_prev K̂ D̂
    confidence m* | ψ detected | estimator row by row | delay line row by row]``."""
    for i, v in enumerate((s.delta_inertia, s.inertia, s.damping, s.previous_inertia,
                           s.stiffness, s.arm_damping, s.confidence, s.target)):  # fmt: skip
        x[6 * i : 6 * i + 6] = v
    x[48], x[49] = s.psi, 1.0 if s.detected else 0.0
    x[50:VECTOR_SIZE] = s.estimator.reshape(-1)
    x[VECTOR_SIZE:] = s.delay.reshape(-1)


def scheduled_from_vector(x) -> ScheduledState:
    """The state in ``x`` (views of it: ``x`` must be a private copy); inverse of
    :func:`scheduled_to_vector`."""
    v = [x[6 * i : 6 * i + 6] for i in range(8)]
    n = (x.size - VECTOR_SIZE) // (6 * _DELAY_ROWS)
    return ScheduledState(
        v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], float(x[48]), bool(x[49] > 0.5),
        x[50:VECTOR_SIZE].reshape(_EST_ROWS, 6), x[VECTOR_SIZE:].reshape(_DELAY_ROWS * n, 6),
    )  # fmt: skip


__all__ = [
    "SCHEDULES",
    "VECTOR_SIZE",
    "filters_only",
    "scheduled_from_vector",
    "scheduled_to_vector",
    "scheduled_vector_size",
    "ScheduledParams",
    "critical_inertia",
    "ScheduledState",
    "estimate_step",
    "probe_offset",
    "scheduled_initial_state",
    "scheduled_step",
]
