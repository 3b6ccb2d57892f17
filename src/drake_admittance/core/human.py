"""The human hand as a scheduled spring-damper (docs/design.md §Closed loop), pure numpy.

``F = K_h(t) (x_h(t) − x) + D_h(t) (ẋ_h(t) − ẋ)`` at the handle frame E, expressed in W: the
wrench the hand applies **on the robot** [N·m, N]. Rotational errors are the rotation vector
of ``R_h R_WEᵀ`` [rad]; translational errors in m. ``K_h, D_h`` blend between a relaxed and a
stiff level with the stiffening level ``σ(t) ∈ [0, 1]`` of the scheduled episodes.
"""

import math

import numpy as np


def stiffening_level(episodes, t: float) -> float:
    """``σ(t) ∈ [0, 1]``: 0 relaxed, 1 stiff; linear ramps; overlapping episodes take the max.

    Args:
        episodes: objects with ``start, ramp_up, hold, ramp_down`` [s].
        t: time [s].
    """
    level = 0.0
    for e in episodes:
        u = t - e.start
        if u <= 0.0:
            continue
        if u < e.ramp_up:
            s = u / e.ramp_up
        elif u <= e.ramp_up + e.hold:
            s = 1.0
        elif u < e.ramp_up + e.hold + e.ramp_down:
            s = 1.0 - (u - e.ramp_up - e.hold) / e.ramp_down
        else:
            s = 0.0
        level = max(level, s)
    return level


def stiff_windows(episodes) -> list[tuple[float, float]]:
    """``[(t_begin, t_end)]`` [s] where ``σ = 1`` (the held part of each episode)."""
    return [(e.start + e.ramp_up, e.start + e.ramp_up + e.hold) for e in episodes]


class HandSines:
    """The sum of sines of :func:`hand_motion` with its constants computed once (the one
    home of the equation, evaluated by :func:`hand_motion_of`):
    ``amplitudes`` ``A`` (K, 6) [rad, m], ``frequencies`` (K,) [Hz], ``phases`` (K,) [rad],
    ``ramp_in`` [s]; ``omega = 2π f`` [rad/s] and ``sin_phases = sin φ``."""

    __slots__ = ("amplitudes", "frequencies", "phases", "ramp_in", "omega", "sin_phases")

    def __init__(self, amplitudes, frequencies, phases, ramp_in: float):
        self.amplitudes = np.asarray(amplitudes, dtype=float)
        self.frequencies = np.asarray(frequencies, dtype=float)
        self.phases = np.asarray(phases, dtype=float)
        self.ramp_in = float(ramp_in)
        self.omega = 2.0 * math.pi * self.frequencies
        self.sin_phases = np.sin(self.phases)


def hand_motion_of(motion: HandSines, t: float) -> tuple[np.ndarray, np.ndarray]:
    """:func:`hand_motion` of ``motion`` at ``t`` [s], without rebuilding its constants."""
    arg = motion.omega * t
    arg += motion.phases
    s = np.sin(arg)
    s -= motion.sin_phases
    c = np.cos(arg)
    c *= motion.omega
    A = motion.amplitudes
    x = s.dot(A)  # .dot: the BLAS call of ``@`` (the same bits), less overhead
    v = c.dot(A)
    ramp_in = motion.ramp_in
    if ramp_in > 0.0 and t < ramp_in:
        u = max(t, 0.0) / ramp_in
        r, dr = u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u) / ramp_in
        return r * x, r * v + dr * x
    return x, v


def hand_motion(
    amplitudes: np.ndarray, frequencies: np.ndarray, phases: np.ndarray, ramp_in: float, t: float
) -> tuple[np.ndarray, np.ndarray]:
    """Offset of the hand from its start pose and its velocity at ``t``.

    ``δx_h(t) = r(t) Σ_k A_k (sin(ω_k t + φ_k) − sin φ_k)`` with the fade-in ``r(t)`` rising
    smoothly (cubic) from 0 to 1 over ``ramp_in`` s. Returns ``(δx_h, ẋ_h)`` (6,) each, in
    rad, m and rad/s, m/s.

    Args:
        amplitudes: ``A`` (K, 6) [rad, m]; frequencies: ``f`` (K,) [Hz]; phases: ``φ`` (K,)
        [rad]; ramp_in: fade-in time [s]; t: time [s].
    """
    return hand_motion_of(HandSines(amplitudes, frequencies, phases, ramp_in), t)


def rotation_log(R: np.ndarray) -> np.ndarray:
    """Rotation vector [rad] of the rotation matrix ``R`` (3,)."""
    c = max(-1.0, min(1.0, 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)))
    th = math.acos(c)
    axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if th < 1e-9:
        return 0.5 * axis
    return th / (2.0 * math.sin(th)) * axis if th < math.pi - 1e-6 else _log_near_pi(R, th)


def _log_near_pi(R: np.ndarray, th: float) -> np.ndarray:
    B = 0.5 * (R + np.eye(3))
    k = int(np.argmax(np.diag(B)))
    axis = B[:, k] / math.sqrt(max(B[k, k], 1e-300))
    return th * axis


def human_wrench(
    stiffness: np.ndarray,
    damping: np.ndarray,
    p_h: np.ndarray,
    R_h: np.ndarray,
    V_h: np.ndarray,
    p_WE: np.ndarray,
    R_WE: np.ndarray,
    V_WE: np.ndarray,
    max_force: float = math.inf,
    max_torque: float = math.inf,
) -> np.ndarray:
    """``F = K (x_h − x) + D (ẋ_h − ẋ)`` [N·m, N] (6,), rotational part first, saturated
    like a muscle: the translational part is scaled down to norm ``max_force`` [N] when
    longer, the rotational part to ``max_torque`` [N·m] (:func:`saturate_wrench`).

    Args:
        stiffness: ``K_h`` [N·m/rad, N/m] (6,); damping: ``D_h`` [N·m·s/rad, N·s/m] (6,).
        p_h, R_h: the hand's intended position [m] (3,) and orientation (3, 3) in W.
        V_h: the hand's intended velocity [rad/s, m/s] (6,).
        p_WE, R_WE, V_WE: the handle's measured pose and spatial velocity in W.
        max_force, max_torque: the hand's strength [N], [N·m] (default unbounded).
    """
    err = np.empty(6)
    err[3:] = p_h - p_WE
    if any(stiffness[:3].tolist()):  # a Python test: a numpy .any() costs ~3 operations
        err[:3] = rotation_log(R_h @ R_WE.T)
    else:
        err[:3] = 0.0
    return saturate_wrench(stiffness * err + damping * (V_h - V_WE), max_force, max_torque)


def saturate_wrench(F: np.ndarray, max_force: float, max_torque: float) -> np.ndarray:
    """``F`` [N·m, N] (6,) with its translational part scaled to norm ≤ ``max_force`` [N]
    and its rotational part to norm ≤ ``max_torque`` [N·m], directions kept; returned
    unchanged (the same array) when both are within the bounds.

    Why (docs/safety.md): the spring-damper alone pulls with ``K_h |x_h − x|`` however far
    the intended motion runs ahead of a handle that does not follow (a protective stop
    holding the arm, a heavy admittance): 4000 N/m × 10 cm is 400 N, more than a hand can
    push, and more than the arm's joints can hold at this lever. A human's maximum voluntary
    push or pull with one hand is of the order of 100–250 N, the forearm's twist about
    10 N·m. Scaling a spring-damper force by a factor in (0, 1] keeps it a force the hand
    applies from outside: the port and the plant balances account it as any other.
    """
    f = math.sqrt(F[3] * F[3] + F[4] * F[4] + F[5] * F[5])
    m = math.sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2])
    if not (f > max_force or m > max_torque):
        return F
    F = F.copy()
    if f > max_force:
        F[3:] *= max_force / f
    if m > max_torque:
        F[:3] *= max_torque / m
    return F
