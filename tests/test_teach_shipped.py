"""What walk-through programming must show, on the shipped teaching scenarios (the whole
guided run, then the replay): every logged pose of the replayed end effector within 1 mm
(and 1°) of the taught path, no joint above its velocity limit, the arm at the end within
1.2 × Toppra's own duration; all measured from the replay's log."""

from __future__ import annotations

import numpy as np
import pytest

from drake_admittance import robot
from drake_admittance.replay import run_replay
from drake_admittance.scenario import load_scenario
from drake_admittance.teach import teach

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("name", ["teach_xyz", "teach_wrist"])
def test_a_shipped_lesson_replays_within_a_millimetre(name):
    path, guided = teach(load_scenario(name), progress=False)
    assert guided.metrics["completed"] and guided.metrics["passivity_violations"] == 0
    m0 = np.array(guided.scenario.controller.nominal_inertia)
    raised = guided.arrays["inertia"] > 2.0 * m0  # the stiffening is part of the lesson:
    assert raised[:, guided.arrays["active_dofs"]].any()  # the adapter raised an inertia
    result = run_replay(path)
    m, log = result.metrics, result.arrays
    assert m["max_path_error_mm"] <= 1.0, m
    assert m["max_angle_error_deg"] <= 1.0, m
    ratio = np.abs(log["v"]) / robot.QDOT_LIMIT_RAD_S
    assert ratio.max() == pytest.approx(m["max_joint_velocity_ratio"]) and ratio.max() < 1.0
    assert m["arrived"] and 1.0 <= m["duration_ratio"] <= 1.2, m
    assert not np.any(log["protective_stop"])
    turns = np.ptp(np.unwrap(np.arctan2(path.R_WE[:, 1, 0], path.R_WE[:, 0, 0])))
    assert (turns > 0.5) == (name == "teach_wrist")  # the wrist lesson turns the handle
