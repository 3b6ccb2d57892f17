"""The calibration scenario's ψ log tunes ε (issue 4; paper Section III): the tuned value is
the 0.9999 quantile of a lognormal fitted by an independent MLE (scipy.stats), and the
relaxed run that produced the log almost never exceeds it."""

import numpy as np
import pytest
from scipy import stats

from drake_admittance.scenario import load_scenario
from drake_admittance.simulation import run_scenario, tuning_samples
from drake_admittance.tuning import tune_threshold


@pytest.mark.slow
def test_calibration_run_tunes_the_lognormal_quantile():
    scenario = load_scenario("calibration")
    run = run_scenario(scenario, progress=False)
    assert run.metrics["completed"]
    psi = tuning_samples(run.arrays)
    result = tune_threshold(psi, scenario.controller.period, model="lognormal")
    assert result.valid, result.reasons
    # independent of the tuning code: scipy's lognormal MLE with the location fixed at 0
    shape, _, scale = stats.lognorm.fit(psi, floc=0)
    assert result.epsilon == pytest.approx(stats.lognorm.ppf(0.9999, shape, scale=scale), rel=1e-6)
    # the relaxed run never reaches it
    assert np.mean(psi > result.epsilon) <= 1e-4
