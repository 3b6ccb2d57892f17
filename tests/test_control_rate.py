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
