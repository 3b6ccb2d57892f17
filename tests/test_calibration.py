"""The calibration scenario tunes the ε that fig2 ships (issue 4; paper Section III)."""

import numpy as np
import pytest

from drake_admittance.scenario import load_scenario
from drake_admittance.simulation import run_scenario, tuning_samples
from drake_admittance.tuning import tune_threshold


@pytest.mark.slow
def test_calibration_run_rederives_the_shipped_threshold():
    scenario = load_scenario("calibration")
    run = run_scenario(scenario, progress=False)
    assert run.metrics["completed"]
    psi = tuning_samples(run.arrays)
    result = tune_threshold(psi, scenario.controller.period, model="lognormal")
    assert result.valid, result.reasons
    shipped = load_scenario("fig2").controller.threshold
    assert result.epsilon == pytest.approx(shipped, rel=0.01)
    # the relaxed run never reaches it
    assert np.mean(psi > result.epsilon) <= 1e-4
