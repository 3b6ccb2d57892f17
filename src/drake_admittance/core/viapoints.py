"""The hand's intended motion through via-points (``human.via_points``), pure numpy.

A teaching hand goes somewhere: from its start pose to via-point 1, holds it for a dwell,
moves on to via-point 2, ... and holds the last one. Each move is a minimum-jerk profile
``σ(u) = 10u³ − 15u⁴ + 6u⁵`` of ``u = (t − t_k) / T_k`` ∈ [0, 1] (zero velocity and
acceleration at both ends, the smoothest point-to-point reach of a human arm: Flash & Hogan
1985). Along a move the position goes straight, ``p = p_a + σ (p_b − p_a)``, and the
orientation turns about one fixed axis in W, ``Q = exp(σ w) Q_a`` with
``w = log(Q_b Q_aᵀ)``, so the angular velocity is exactly ``ω = σ̇ w`` [rad/s].

A via-point's ``offset`` ``[rx, ry, rz, x, y, z]`` [rad, m] is from the hand's start pose
``(p_0, R_0)``: position ``p_0 + offset[3:]``, orientation ``exp(offset[:3]) R_0`` (a rotation
vector in W, the convention of the sine motion of :mod:`drake_admittance.core.human`).
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from drake_admittance.core.admittance import rotation_exp
from drake_admittance.core.ik import rotation_log


def minimum_jerk(u: float) -> tuple[float, float]:
    """``(σ(u), dσ/du)`` of the minimum-jerk profile ``σ = 10u³ − 15u⁴ + 6u⁵``, with ``u``
    clipped to [0, 1] (so ``σ`` is 0 before and 1 after; ``dσ/du`` 0 outside)."""
    if u <= 0.0:
        return 0.0, 0.0
    if u >= 1.0:
        return 1.0, 0.0
    v = 1.0 - u
    ds = 30.0 * u * u * v * v
    if u > 0.5:  # σ(u) = 1 − σ(1 − u): exactly symmetric, and never above 1 by rounding
        return 1.0 - v * v * v * (10.0 + v * (-15.0 + 6.0 * v)), ds
    return u * u * u * (10.0 + u * (-15.0 + 6.0 * u)), ds


class ViaPointPlan:
    """The via-point motion with its constants computed once.

    Args:
        offsets: (K, 6) [rad, m], each via-point's offset from the start pose (K ≥ 1).
        moves: (K,) [s], > 0: how long the move to via-point k takes.
        dwells: (K,) [s], ≥ 0: how long the hand holds via-point k before the next move.

    Attributes: ``starts`` (K,) [s], when move k begins; ``ends`` (K,) [s], when it arrives;
    ``p`` (K + 1, 3) [m] and ``Q`` (K + 1, 3, 3) the poses (index 0: the start, offset 0);
    ``dp`` (K, 3) [m] and ``w`` (K, 3) [rad] each move's translation and rotation vector;
    ``duration`` [s]: the end of the last dwell.
    """

    __slots__ = ("starts", "ends", "moves", "p", "Q", "dp", "w", "duration", "_starts_list")

    def __init__(self, offsets, moves, dwells):
        off = np.asarray(offsets, dtype=float).reshape(-1, 6)
        self.moves = np.asarray(moves, dtype=float).reshape(-1)
        dwells = np.asarray(dwells, dtype=float).reshape(-1)
        if not off.shape[0] == self.moves.size == dwells.size or off.shape[0] == 0:
            raise ValueError(
                f"via_points: need as many offsets, moves and dwells (≥ 1), got "
                f"{off.shape[0]}, {self.moves.size}, {dwells.size}"
            )
        if not (np.isfinite(off).all() and np.all(self.moves > 0) and np.all(dwells >= 0)):
            raise ValueError("via_points: offsets finite, moves > 0 [s], dwells ≥ 0 [s]")
        k = off.shape[0]
        self.p = np.vstack([np.zeros(3), off[:, 3:]])
        self.Q = np.stack([np.eye(3)] + [rotation_exp(r) for r in off[:, :3]])
        self.dp = np.diff(self.p, axis=0)
        self.w = np.array([rotation_log(self.Q[i + 1] @ self.Q[i].T) for i in range(k)])
        spans = self.moves + dwells
        self.starts = np.concatenate([[0.0], np.cumsum(spans)[:-1]])
        self.ends = self.starts + self.moves
        self.duration = float(np.sum(spans))
        self._starts_list = self.starts.tolist()


def via_point_motion(plan: ViaPointPlan, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The hand's offset from its start pose at ``t`` [s]: ``(δp (3,) [m], Q (3, 3), V (6,))``
    with the intended position ``p_0 + δp``, orientation ``Q R_0`` and spatial velocity
    ``V = [ω, ṗ]`` [rad/s, m/s] in W. Before ``t = 0`` the hand is at its start pose; after
    the last move it holds the last via-point."""
    k = bisect.bisect_right(plan._starts_list, t) - 1  # the move under way (or held after)
    if k < 0:
        return np.zeros(3), np.eye(3), np.zeros(6)
    T = plan.moves[k]
    s, ds = minimum_jerk((t - plan.starts[k]) / T)
    sd = ds / T
    V = np.empty(6)
    V[:3] = sd * plan.w[k]
    V[3:] = sd * plan.dp[k]
    dp = plan.p[k] + s * plan.dp[k]
    if s == 1.0:
        return dp, plan.Q[k + 1].copy(), V
    w = plan.w[k]
    Q = rotation_exp(s * w) @ plan.Q[k] if math.fsum(np.abs(w)) > 0.0 else plan.Q[k].copy()
    return dp, Q, V
