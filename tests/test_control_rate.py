"""A controller at another rate than the plant: ``controller.period: 0.005`` (an iiwa's
status period through its driver) with the plant at ``robot.time_step`` 1 ms."""

from __future__ import annotations

import numpy as np
import pytest

from drake_admittance.diagram import MakeAdmittanceDiagram
from drake_admittance.scenario import load_scenario, with_overrides
from drake_admittance.simulation import run_scenario

#: the systems of the closed loop that belong to the robot, the hand and the sensor: they
#: run at the plant's time step whatever the controller's period
PLANT_SIDE = {"reference_filter", "protective_stop", "human", "sensor_filter"}
#: the controller, its measurement and IK, and the transport delays between robot and
#: controller: at the controller's period
CONTROLLER_SIDE = {
    "admittance", "tank", "detector", "passivity_monitor", "wrench_guard", "ee_sensor",
    "diffik", "command_delay", "sensor_delay",
}  # fmt: skip


@pytest.mark.slow
def test_simulate_runs_the_controller_at_its_period_and_the_plant_at_1_ms():
    s = load_scenario("fig2_200hz")
    assert s.controller.period == 0.005 and s.robot.time_step == 0.001
    loop = MakeAdmittanceDiagram(s)
    periods = {}
    for system in loop.diagram.GetSystems():
        attr = system.GetUniquePeriodicDiscreteUpdateAttribute()
        if attr is not None:
            periods[system.get_name()] = attr.period_sec()
    assert PLANT_SIDE | CONTROLLER_SIDE <= set(periods)
    assert {k: periods[k] for k in PLANT_SIDE} == dict.fromkeys(PLANT_SIDE, 0.001)
    assert {k: periods[k] for k in CONTROLLER_SIDE} == dict.fromkeys(CONTROLLER_SIDE, 0.005)
    assert loop.plant.time_step() == 0.001


@pytest.mark.slow
def test_a_5_ms_run_logs_one_row_per_period():
    s = with_overrides(load_scenario("fig2_200hz"), duration=0.5)
    r = run_scenario(s, progress=False)
    t = r.arrays["t"]
    np.testing.assert_allclose(np.diff(t), 0.005, atol=1e-12)
    assert t.size == 101 and r.metrics["completed"]
    # the protective stop runs at 1 ms: its code is logged every 5 ms, 0 in this quiet start
    assert not np.any(r.arrays["protective_stop"])


@pytest.mark.slow
def test_the_200hz_calibration_guides_calmly_for_60_s_and_tunes_its_epsilon():
    """``calibration_200hz`` (m(0) = 1 kg, the 1 kHz run's 0.5 kg being unstable at 5 ms):
    62 s without a protective stop, its envelope below the 10 mm/s onset, a valid log whose
    tail-model ε is the one ``fig2_200hz`` ships (rounded to 4 digits there); the lognormal's
    is its ``paper`` ε."""
    from conftest import scenario_run

    from drake_admittance.envelope import oscillation_envelope
    from drake_admittance.simulation import tuning_samples
    from drake_admittance.tuning import tune_threshold

    r = scenario_run("calibration_200hz")
    a = r.arrays
    assert r.metrics["completed"] and r.metrics["protective_stop_time"] is None
    assert a["t"][-1] == pytest.approx(62.0) and np.allclose(np.diff(a["t"]), 0.005)
    after = a["t"] >= float(a["tuning_start"])
    env = oscillation_envelope(a["t"], a["ee_velocity"], a["active_dofs"])
    assert env[after].max() < 10.0
    psi = tuning_samples(a)
    shipped = load_scenario("fig2_200hz").controller
    tail = tune_threshold(psi, 0.005)
    assert tail.valid, tail.reasons
    assert tail.epsilon == pytest.approx(shipped.threshold, rel=1e-3)
    assert shipped.strategy_thresholds["robust"] == shipped.threshold
    paper = tune_threshold(psi, 0.005, model="lognormal")
    assert paper.epsilon == pytest.approx(shipped.strategy_thresholds["paper"], rel=5e-3)


@pytest.mark.slow
def test_after_a_protective_stop_at_200hz_the_reference_stays_with_the_arm():
    """fig2_200hz with the fixed admittance trips its protective stop (≈ 2.36 s, joint 4);
    sampled every control tick from then on, the admittance's reference follows the braked
    arm one tick behind (within the 5 ms of the arm's braking motion: ≤ 3 mm, where 1 kHz
    keeps 1 mm), is on it (≤ 1 mm, ≤ 1 mrad) once the brake has stopped it
    (``robot.stop_braking_time``), at rest all along, nothing detected, no inertia, tank or
    port work moving."""
    from test_stop_hold import _run_sampling_the_reference

    from drake_admittance.scenario import with_strategy

    s = with_overrides(with_strategy(load_scenario("fig2_200hz"), "fixed"), duration=3.0)
    r, samples = _run_sampling_the_reference(s, chunk=0.005)
    a, m = r.arrays, r.metrics
    t_stop = m["protective_stop_time"]
    assert 2.3 < t_stop < 2.45
    k = int(np.flatnonzero(a["protective_stop"] != 0)[0])
    later = samples[samples[:, 0] > t_stop + 1e-9]
    braked = later[:, 0] > t_stop + s.robot.stop_braking_time + s.controller.period + 1e-9
    assert later.shape[0] >= 100 and braked.sum() >= 80
    assert later[:, 1].max() <= 3e-3 and later[braked, 1].max() <= 1e-3
    assert later[braked, 2].max() <= 1e-3
    assert not a["reference_velocity"][k + 1 :].any() and not a["detected"][k + 1 :].any()
    assert np.ptp(a["inertia"][k:], axis=0).max() == 0.0
    assert np.ptp(a["tank_energy"][k + 1 :]) == 0.0 and np.ptp(a["port_work"][k + 1 :]) == 0.0
    assert m["passivity_violations"] == 0 and m["deficit"] == 0.0
