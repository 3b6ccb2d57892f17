"""Core detection index, eq. (6)–(9) as docs/design.md §Detector, checked against a plain-Python
formula."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_admittance.core import DetectorParams, detection_index

XD = [1.0, 1.2, 1.4, 0.5, 0.6, 0.7]  # Ẋ
XDD = [10.0, 12.0, 14.0, 5.0, 6.0, 7.0]  # Ẍ
RD = [8.0, 9.0, 10.0, 10.0, 10.0, 10.0]  # R_d = d(0)/m(0)


def ref_psi(ref_v, ref_a, meas_v, meas_a, active):
    total = 0.0
    for j in range(6):
        if not active[j]:
            continue
        e_dot = (ref_v[j] - meas_v[j]) / XD[j]
        e_ddot = (ref_a[j] - meas_a[j]) / XDD[j]
        total += (e_ddot + RD[j] * e_dot) ** 2
    return math.sqrt(total)


@pytest.mark.parametrize(
    "active",
    [
        (True,) * 6,
        (False, False, False, True, False, False),
        (True, False, True, False, True, False),
    ],
)
def test_index_and_flag_match_the_formula(active):
    rng = np.random.default_rng(5)
    samples = [[rng.normal(0, 0.1, 6) for _ in range(4)] for _ in range(2000)]
    eps = float(np.median([ref_psi(*x, active) for x in samples]))  # about half detect
    p = DetectorParams(eps, XD, XDD, RD, 1e-3, active)
    flags = []
    for rv, ra, mv, ma in samples:
        psi, det = detection_index(p, rv, ra, mv, ma)
        expected = ref_psi(rv, ra, mv, ma, active)
        assert psi == pytest.approx(expected, rel=1e-9, abs=1e-15)
        assert det == (expected > eps)
        assert isinstance(det, bool | np.bool_)
        flags.append(det)
    assert any(flags) and not all(flags)  # both outcomes were exercised


def test_flag_is_strictly_greater_than_threshold():
    active = (False, False, False, True, False, False)
    # ψ = |R_d ė| = 10 * 0.05/0.5 = 1 exactly for DOF 3
    rv = np.array([0, 0, 0, 0.05, 0, 0.0])
    zero = np.zeros(6)
    psi, _ = detection_index(
        DetectorParams(2.0, XD, XDD, RD, active_dofs=active), rv, zero, zero, zero
    )
    assert psi == pytest.approx(1.0, rel=1e-15)
    _, at = detection_index(
        DetectorParams(psi, XD, XDD, RD, active_dofs=active), rv, zero, zero, zero
    )
    assert not at  # ψ = ε is not a detection (eq. 9: ψ ≤ ε is the quiet case)
    _, below = detection_index(
        DetectorParams(psi * (1 - 1e-12), XD, XDD, RD, active_dofs=active), rv, zero, zero, zero
    )
    assert below


def test_inactive_dofs_are_ignored_even_with_huge_errors():
    active = (False, False, False, True, False, False)
    p = DetectorParams(0.5, XD, XDD, RD, active_dofs=active)
    rv = np.array([1e6, -1e6, 1e6, 0.01, 1e6, -1e6])
    ra = np.array([1e9, 1e9, -1e9, 0.02, 1e9, 1e9])
    mv = np.array([-1e6, 1e6, 0.0, 0.0, 0.0, 1e6])
    ma = np.zeros(6)
    psi, det = detection_index(p, rv, ra, mv, ma)
    assert psi == pytest.approx(abs(0.02 / 5.0 + 10.0 * 0.01 / 0.5), rel=1e-12)
    assert not det
    # the same inputs with every DOF active detect
    _, det_all = detection_index(DetectorParams(0.5, XD, XDD, RD), rv, ra, mv, ma)
    assert det_all


def test_velocity_and_acceleration_errors_can_cancel():
    """ψ is the norm of the *sum* ë + R_d ė, not of the two parts separately."""
    p = DetectorParams(1e-6, XD, XDD, RD)
    rv = np.zeros(6)
    mv = np.zeros(6)
    mv[3] = 0.05  # ė_3 = −0.1, R_d ė = −1
    ra = np.zeros(6)
    ra[3] = 5.0  # ë_3 = +1
    psi, det = detection_index(p, rv, ra, mv, np.zeros(6))
    assert psi == pytest.approx(0.0, abs=1e-14)
    assert not det


def test_perfect_tracking_gives_zero():
    p = DetectorParams(1e-9, XD, XDD, RD)
    x = np.arange(6.0)
    psi, det = detection_index(p, x, 2 * x, x, 2 * x)
    assert psi == 0.0 and not det


# --- validation (docs/design.md §Controller blocks) -----------------------------------------------

GOOD = {
    "threshold": 1.0,
    "velocity_bounds": XD,
    "acceleration_bounds": XDD,
    "damping_ratio": RD,
    "period": 1e-3,
    "active_dofs": (True,) * 6,
}


def _bad(vec, j, value):
    out = list(vec)
    out[j] = value
    return out


@pytest.mark.parametrize(
    ("name", "value"),
    [
        ("threshold", 0.0),
        ("threshold", -1.0),
        ("threshold", float("nan")),
        ("threshold", float("inf")),
        ("velocity_bounds", _bad(XD, 2, 0.0)),
        ("velocity_bounds", _bad(XD, 4, -1.0)),
        ("velocity_bounds", _bad(XD, 0, float("nan"))),
        ("velocity_bounds", XD[:5]),
        ("velocity_bounds", XD + [1.0]),
        ("acceleration_bounds", _bad(XDD, 1, 0.0)),
        ("acceleration_bounds", _bad(XDD, 5, float("nan"))),
        ("acceleration_bounds", [1.0] * 3),
        ("damping_ratio", _bad(RD, 3, 0.0)),
        ("damping_ratio", _bad(RD, 3, -10.0)),
        ("damping_ratio", _bad(RD, 3, float("inf"))),
        ("damping_ratio", [[1.0] * 6]),
        ("period", 0.0),
        ("period", float("nan")),
        ("active_dofs", (True,) * 5),
        ("active_dofs", (False,) * 6),
    ],
)
def test_invalid_arguments_are_rejected(name, value):
    kwargs = dict(GOOD)
    kwargs[name] = value
    with pytest.raises(ValueError, match=name):
        DetectorParams(**kwargs)
