"""Whole-loop tests of the docs/design.md §Closed loop diagram on short versions of the shipped
scenarios."""

import numpy as np
import pytest
from conftest import short_run

from drake_admittance.core.passivity import is_passive
from drake_admittance.scenario import load_scenario, shipped_scenarios, with_overrides
from drake_admittance.simulation import highpass_velocity, run_scenario


@pytest.fixture(scope="module")
def adaptive():
    # fig2's first 3 s (its first stiffening starts at 2.0 s, its stiff hold at 2.3 s),
    # shared with the other modules that need this run
    return short_run("fig2", True)


@pytest.fixture(scope="module")
def fixed():
    return short_run("fig2", False)


def test_shipped_scenarios_load():
    names = set(shipped_scenarios())
    assert {"fig2", "calibration"} <= names
    for name in names:
        s = load_scenario(name)
        assert s.duration > 0


@pytest.mark.slow
def test_log_rows_reproduce_the_admittance_recursion(adaptive):
    """Row n holds the values at t_n before that tick's updates (docs/design.md §Logs)."""
    a = adaptive.arrays
    h = adaptive.scenario.controller.period
    F, v, m, d = a["wrench"], a["reference_velocity"], a["inertia"], a["damping"]
    mask = a["active_dofs"].astype(float)
    v_next = (m[:-1] * v[:-1] + h * F[:-1]) / (m[:-1] + h * d[:-1]) * mask
    np.testing.assert_allclose(v[1:], v_next, rtol=1e-9, atol=1e-12)
    K = 0.5 * np.sum(m[:-1] * v[1:] ** 2, axis=1)
    np.testing.assert_allclose(a["kinetic_energy"][1:], K, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(np.diff(a["t"]), h, atol=1e-12)


@pytest.mark.slow
def test_port_work_and_passivity_from_the_log(adaptive):
    a = adaptive.arrays
    h = adaptive.scenario.controller.period
    W = np.concatenate(
        [[0.0], np.cumsum(h * np.sum(a["wrench"][:-1] * a["reference_velocity"][1:], axis=1))]
    )
    np.testing.assert_allclose(a["port_work"], W, rtol=1e-9, atol=1e-12)
    H = a["kinetic_energy"] + a["tank_energy"]
    assert is_passive(a["port_work"], H, H[0]).all()
    assert np.all(a["deficit"] == 0.0)
    assert np.all(a["tank_energy"] >= adaptive.scenario.controller.min_energy)


@pytest.mark.slow
def test_adaptation_detects_and_damps_the_stiff_arm(adaptive):
    m = adaptive.metrics
    w = m["windows"][0]
    assert w["detections"] > 0, "the stiffening must be detected"
    # settled within 1 s of the oscillation's onset, and quiet at the end of the stiff hold
    assert not w["still_oscillating"] and w["settle_time"] <= 1.0
    assert w["residual_mm_s"] <= 5.0
    assert m["relaxed_detection_fraction"] <= 1e-3
    assert m["peak_inertia"] > 2 * adaptive.scenario.controller.nominal_inertia[3]
    a = adaptive.arrays
    assert all(np.isfinite(v).all() for v in a.values() if isinstance(v, np.ndarray))


@pytest.mark.slow
def test_fixed_admittance_oscillates_where_adaptive_does_not(adaptive, fixed):
    """The oscillation the paper is about is really there without adaptation."""
    s = adaptive.scenario
    begin = s.human.episodes[0].start + s.human.episodes[0].ramp_up
    rms = []
    for run in (adaptive, fixed):
        t = run.arrays["t"]
        hf = highpass_velocity(run.arrays["ee_velocity"][:, 3:4], s.controller.period)[:, 0]
        win = t >= begin
        rms.append(np.sqrt(np.mean(hf[win] ** 2)))
    assert rms[1] >= 5 * rms[0], f"fixed {rms[1]:.4f} vs adaptive {rms[0]:.4f} m/s"
    assert fixed.metrics["peak_inertia"] == pytest.approx(0.5)
    assert np.all(fixed.arrays["inertia"] == fixed.arrays["inertia"][0])


@pytest.mark.slow
def test_relaxed_arm_is_stable_with_the_nominal_admittance():
    s = with_overrides(load_scenario("fig2"), duration=1.9, **{"controller.adaptation": False})
    r = run_scenario(s, progress=False)
    hf = highpass_velocity(r.arrays["ee_velocity"][:, 3:4], s.controller.period)[:, 0]
    assert np.sqrt(np.mean(hf[r.arrays["t"] > 0.5] ** 2)) < 0.01  # m/s
    assert r.metrics["relaxed_detection_fraction"] == 0.0


@pytest.mark.slow
@pytest.mark.parametrize("adaptation", [True, False], ids=["adaptive", "fixed"])
@pytest.mark.parametrize("name", sorted(shipped_scenarios()))
def test_every_shipped_scenario_is_passive(name, adaptation):
    """The margin is ≥ 0 at every tick of every shipped scenario, with and without
    adaptation, and every inertia increase stays within eq. (22)'s per-tick budget, checked
    from the log's ``inertia``, ``reference_velocity`` and ``tank_energy`` alone (the first
    2.5 s of each, which covers the first stiffening where there is one; fig2 and
    fig2_robust 3 s, sensor-faults all 4 s: conftest.SHORT_RUN, the runs
    test_passivity_monitor checks too)."""
    r = short_run(name, adaptation)
    a = r.arrays
    H = a["kinetic_energy"] + a["tank_energy"]
    assert is_passive(a["port_work"], H, H[0]).all()
    assert r.metrics["passivity_violations"] == 0
    assert np.all(a["deficit"] == 0.0)
    assert r.metrics["budget_violations"] == 0
    if adaptation and r.scenario.controller.strategy in ("paper", "robust"):
        rose = np.any(np.diff(a["inertia"], axis=0) > 0.0)
        assert (r.metrics["budget_margin_min"] is not None) == bool(rose)
