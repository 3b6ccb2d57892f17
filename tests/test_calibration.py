"""The calibration scenario's ψ log tunes ε (issue 4; paper Section III): the tuned value is
the 0.9999 quantile of a lognormal fitted by an independent MLE (scipy.stats), and the
relaxed run that produced the log almost never exceeds it; the tail model keeps its promise on
the same run (issue 12)."""

import numpy as np
import pytest
from conftest import scenario_run
from scipy import stats

from drake_admittance.scenario import load_scenario
from drake_admittance.simulation import tuning_samples
from drake_admittance.tuning import tune_threshold


@pytest.mark.slow
def test_calibration_run_tunes_the_lognormal_quantile():
    scenario = load_scenario("calibration")
    run = scenario_run("calibration")  # shared with test_user_scenario (62 s, once)
    assert run.metrics["completed"]
    psi = tuning_samples(run.arrays)
    h = scenario.controller.period
    result = tune_threshold(psi, h, model="lognormal")
    assert result.valid, result.reasons
    # independent of the tuning code: scipy's lognormal MLE with the location fixed at 0
    shape, _, scale = stats.lognorm.fit(psi, floc=0)
    assert result.epsilon == pytest.approx(stats.lognorm.ppf(0.9999, shape, scale=scale), rel=1e-6)
    # the relaxed run never reaches it
    assert np.mean(psi > result.epsilon) <= 1e-4
    # the tail model on the same samples: its in-sample exceedance is near the request,
    # within the range of psi (its fit has a finite endpoint just above the largest sample)
    for rate in (60.0, 6.0):
        tail = tune_threshold(psi, h, false_alarms_per_minute=rate)
        assert tail.model == "tail" and tail.valid
        requested = rate * h / 60.0
        assert requested / 3 <= np.mean(psi > tail.epsilon) <= 3 * requested
        assert np.quantile(psi, 0.99) < tail.epsilon < 1.1 * psi.max()
        assert tail.epsilon < result.epsilon / 5
