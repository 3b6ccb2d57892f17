"""Geometry of taught paths (``core.taught_path``): the distance of poses to a path, its
length, and where the end effector stood still."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drake_admittance.core.admittance import rotation_exp
from drake_admittance.core.taught_path import (
    LENGTH_SCALE,
    arc_length,
    distance_to_path,
    find_dwells,
    rotation_angles,
)


def _line(n=201, length=0.2, turn=0.0):
    """A straight path along x, ``length`` [m], turning by ``turn`` [rad] about z."""
    u = np.linspace(0.0, 1.0, n)
    p = np.column_stack([length * u, np.zeros(n), np.zeros(n)])
    R = np.stack([rotation_exp(np.array([0.0, 0.0, turn * x])) for x in u])
    return p, R


@settings(max_examples=100, deadline=None)
@given(st.floats(1e-4, 3.0))
def test_rotation_angles_are_the_angle_of_the_relative_rotation(theta):
    axis = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    Ra = rotation_exp(np.array([0.2, 0.1, -0.4]))
    Rb = rotation_exp(theta * axis) @ Ra
    assert rotation_angles(Rb, Ra) == pytest.approx(theta, rel=1e-9)


def test_distance_to_a_straight_path_is_the_offset_across_it():
    p, R = _line()
    rng = np.random.default_rng(1)
    along = rng.uniform(0.0, 0.2, 50)
    across = rng.uniform(-2e-3, 2e-3, (50, 2))
    q = np.column_stack([along, across])
    pos, ang, where = distance_to_path(p, R, q, np.repeat(R[:1], 50, axis=0))
    np.testing.assert_allclose(pos, np.linalg.norm(across, axis=1), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(ang, 0.0, atol=1e-12)
    np.testing.assert_allclose(where, along / 0.2 * 200, atol=1e-6)  # the fractional tick


def test_distance_to_a_turning_path_reports_the_angle_at_the_nearest_point():
    p, R = _line(turn=1.0)
    i = 120
    off = math.radians(0.5)
    Rq = rotation_exp(np.array([off, 0.0, 0.0])) @ R[i]
    pos, ang, where = distance_to_path(p, R, p[i : i + 1], Rq[None])
    assert pos[0] == pytest.approx(0.0, abs=1e-5) and where[0] == pytest.approx(i, abs=0.05)
    assert ang[0] == pytest.approx(off, rel=1e-3)


def test_arc_length_counts_rotation_at_the_length_scale():
    p, R = _line(length=0.2, turn=0.5)
    s = arc_length(p, R)
    assert s[0] == 0.0 and np.all(np.diff(s) > 0)
    assert s[-1] == pytest.approx(math.hypot(0.2, LENGTH_SCALE * 0.5), rel=1e-9)


def test_find_dwells_finds_the_stand_stills_long_enough():
    h = 1e-3
    t = h * np.arange(5001)
    x = np.interp(t, [0, 1, 1.5, 2.5, 2.6, 3.2, 5.0], [0, 0.1, 0.1, 0.2, 0.2, 0.3, 0.3])
    p = np.column_stack([x, np.zeros_like(t), np.zeros_like(t)])
    R = np.repeat(np.eye(3)[None], t.size, axis=0)
    dwells = find_dwells(t, p, R, 0.005, 0.05, 0.3)
    assert len(dwells) == 2  # 1.0–1.5 s and 3.2–5 s; 2.5–2.6 s is too short
    (a0, b0), (a1, b1) = dwells
    assert abs(t[a0] - 1.0) < 0.02 and abs(t[b0] - 1.5) < 0.02
    assert abs(t[a1] - 3.2) < 0.02 and b1 == t.size - 1
    turning = np.stack([rotation_exp(np.array([0.0, 0.0, 0.2 * ti])) for ti in t])
    assert find_dwells(t, p, turning, 0.005, 0.05, 0.3) == []  # 0.2 rad/s is not still
