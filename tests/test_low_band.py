"""benchmarks/low_band.py: the hand velocity it subtracts and the band RMS it reports."""

from __future__ import annotations

import math

import numpy as np
from conftest import benchmark_module

from drake_admittance.core.human import hand_motion
from drake_admittance.scenario import load_scenario


def _module():
    return benchmark_module("low_band")


def test_the_hand_velocity_is_the_derivative_of_the_hand_motion():
    """Against a central difference of the scripted displacement, through the fade-in too."""
    s = load_scenario("unseen")
    m = s.human.motion
    t = np.arange(0.0, 3.0, 1e-3)
    v = _module().hand_velocity(s, t)
    args = (np.asarray(m.amplitudes), np.asarray(m.frequencies), np.asarray(m.phases), m.ramp_in)
    x = np.array([hand_motion(*args, float(ti))[0] for ti in t])
    fd = (x[2:] - x[:-2]) / 2e-3
    assert np.abs(v[1:-1] - fd).max() < 1e-5
    assert np.abs(v[:, 3]).max() > 0.1  # the hand does move along x


def test_the_band_rms_sees_a_2_hz_ringing_only_below_3_hz():
    """A 2 Hz sine of amplitude A: RMS ≈ A/√2 above 1 Hz and ≈ A/√2 / (1 + (3/2)^8) above
    3 Hz (the zero-phase 4th-order Butterworth's gain), over the middle of the record."""
    mod = _module()
    t = np.arange(0.0, 6.0, 1e-3)
    a = 0.02
    u = (a * np.sin(2 * math.pi * 2.0 * t))[:, None]
    mask = (t > 2.0) & (t < 4.0)
    r3, r15, r1 = mod.band_rms(t, u, mask)
    rms = 1e3 * a / math.sqrt(2.0)
    assert abs(r1 - rms) < 0.03 * rms
    assert abs(r3 - rms / (1.0 + 1.5**8)) < 0.1 * rms / (1.0 + 1.5**8)
    assert r3 < 0.05 * r1 < r15
