"""Geometry of a taught path (``drake-admittance teach`` / ``replay``), pure numpy.

A path is a sequence of end-effector poses ``(p_WE [m] (N, 3), R_WE (N, 3, 3))``, one per
control tick. Two poses are compared in one metric that weighs a rotation by a length
``L`` [m/rad] (:data:`LENGTH_SCALE`, a grip radius): ``d² = |Δp|² + L² θ²`` with ``θ`` the
angle of ``R_a R_bᵀ``. The distance of a pose to a path is to the nearest point of the
path's polyline in that metric (between two ticks the position is interpolated linearly,
the rotation along the chord of the matrices, which for ticks 1 ms apart is the geodesic
to 1e-12 rad); it is reported as the position and angle errors at that point.
"""

from __future__ import annotations

import math

import numpy as np

#: m/rad: the length a rotation is worth when poses are compared (a 0.1 m grip radius: 1° ≈
#: 1.7 mm at the fingertips)
LENGTH_SCALE = 0.1


def rotation_angles(R_a: np.ndarray, R_b: np.ndarray) -> np.ndarray:
    """Angles [rad] of ``R_a R_bᵀ`` for stacks (N, 3, 3) (or single matrices), accurate near
    0: ``θ = 2 asin(‖R_a − R_b‖_F / √8)``."""
    d = np.linalg.norm(np.asarray(R_a) - np.asarray(R_b), axis=(-2, -1))
    return 2.0 * np.arcsin(np.minimum(d / math.sqrt(8.0), 1.0))


def pose_embedding(p: np.ndarray, R: np.ndarray, length_scale: float = LENGTH_SCALE):
    """(N, 12) points whose Euclidean distances are the pose metric to second order in θ:
    ``[p, L vec(R) / √2]`` (``‖R_a − R_b‖_F = √2 θ + O(θ³)``)."""
    p = np.asarray(p, dtype=float).reshape(-1, 3)
    R = np.asarray(R, dtype=float).reshape(-1, 9)
    return np.hstack([p, (length_scale / math.sqrt(2.0)) * R])


def arc_length(p: np.ndarray, R: np.ndarray, length_scale: float = LENGTH_SCALE) -> np.ndarray:
    """Cumulative length [m] of the path in the pose metric (N,), 0 at the first pose."""
    p = np.asarray(p, dtype=float)
    R = np.asarray(R, dtype=float)
    if len(p) < 2:
        return np.zeros(len(p))
    step = np.hypot(
        np.linalg.norm(np.diff(p, axis=0), axis=1),
        length_scale * rotation_angles(R[1:], R[:-1]),
    )
    return np.concatenate([[0.0], np.cumsum(step)])


def distance_to_path(ref_p, ref_R, p, R, length_scale: float = LENGTH_SCALE):
    """How far each pose ``(p, R)`` (M,) lies from the path ``(ref_p, ref_R)`` (N ≥ 1).

    Returns ``(position_error [m] (M,), angle_error [rad] (M,), where (M,))``: the errors at
    the nearest point of the path's polyline in the pose metric, and that point as a
    fractional tick index of the path (``j + u``: between ticks ``j`` and ``j + 1``).
    """
    from scipy.spatial import cKDTree

    ref_p = np.asarray(ref_p, dtype=float).reshape(-1, 3)
    ref_R = np.asarray(ref_R, dtype=float).reshape(-1, 3, 3)
    p = np.asarray(p, dtype=float).reshape(-1, 3)
    R = np.asarray(R, dtype=float).reshape(-1, 3, 3)
    ref = pose_embedding(ref_p, ref_R, length_scale)
    x = pose_embedding(p, R, length_scale)
    n = len(ref)
    _, j = cKDTree(ref).query(x)
    best = np.full(len(x), np.inf)
    where = j.astype(float)
    pos = np.linalg.norm(p - ref_p[j], axis=1)
    ang = rotation_angles(R, ref_R[j])
    for lo in (j - 1, j):  # the two polyline pieces that meet at the nearest tick
        ok = (lo >= 0) & (lo + 1 < n)
        a = np.clip(lo, 0, n - 1)
        b = np.clip(lo + 1, 0, n - 1)
        ab = ref[b] - ref[a]
        den = np.einsum("ij,ij->i", ab, ab)
        u = np.where(den > 0, np.einsum("ij,ij->i", x - ref[a], ab) / np.where(den > 0, den, 1), 0)
        u = np.clip(u, 0.0, 1.0)
        d = np.linalg.norm(x - (ref[a] + u[:, None] * ab), axis=1)
        take = ok & (d < best)
        if not take.any():
            continue
        best[take] = d[take]
        where[take] = a[take] + u[take]
        pu = ref_p[a] + u[:, None] * (ref_p[b] - ref_p[a])
        Ru = _chord_rotation(ref_R[a], ref_R[b], u)
        pos[take] = np.linalg.norm(p[take] - pu[take], axis=1)
        ang[take] = rotation_angles(R[take], Ru[take])
    return pos, ang, where


def _chord_rotation(R_a, R_b, u):
    """The rotation nearest to ``(1 − u) R_a + u R_b`` (its polar factor, by SVD)."""
    M = (1.0 - u)[:, None, None] * R_a + u[:, None, None] * R_b
    U, _, Vt = np.linalg.svd(M)
    return U @ Vt


def find_dwells(t, p, R, max_speed: float, max_angular_speed: float, min_duration: float,
                window: float = 0.02) -> list[tuple[int, int]]:  # fmt: skip
    """Where the end effector stood still: ``[(first, last)]`` tick indices of every run of
    ticks at least ``min_duration`` [s] long whose speed, averaged over ``window`` [s], stays
    below ``max_speed`` [m/s] and whose angular speed stays below ``max_angular_speed``
    [rad/s]. ``t`` (N,) [s], ``p`` (N, 3) [m], ``R`` (N, 3, 3)."""
    t = np.asarray(t, dtype=float)
    n = t.size
    if n < 2:
        return []
    dt = np.diff(t)
    speed = np.linalg.norm(np.diff(p, axis=0), axis=1) / dt
    turn = rotation_angles(np.asarray(R)[1:], np.asarray(R)[:-1]) / dt
    k = max(1, int(round(window / float(np.median(dt)))))
    kernel = np.ones(k) / k
    still = (np.convolve(speed, kernel, "same") < max_speed) & (
        np.convolve(turn, kernel, "same") < max_angular_speed
    )
    still = np.concatenate([[still[0]], still])  # tick i: the motion into it
    dwells, start = [], None
    for i, s in enumerate(still.tolist() + [False]):
        if s and start is None:
            start = i
        elif not s and start is not None:
            if t[i - 1] - t[start] >= min_duration:
                dwells.append((start, i - 1))
            start = None
    return dwells
