"""The LCM controller's per-tick shortcuts against the straightforward code (docs/speed.md):
the link monitor's finite tests by sums."""

import numpy as np
import pytest

from drake_admittance.core import link_monitor as lm


def _status(q, v, tau, utime=10_000):
    return lm.Status(utime, len(q), tuple(q), tuple(v), tuple(tau))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("field", ["position", "velocity", "torque"])
def test_the_link_finite_tests_by_sum_are_the_exact_ones(bad, field):
    """``check_status`` refuses a non-finite position or velocity and ``link_step`` zeroes
    a non-finite torque, as the element-wise tests did; finite values whose sum overflows
    pass."""
    params = lm.LinkParams()
    state = lm.link_initial_state(params)
    fields = {"position": [0.1] * 7, "velocity": [0.0] * 7, "torque": [1.0] * 7}
    fields[field][2] = bad
    msg = _status(fields["position"], fields["velocity"], fields["torque"])
    q, v, tau, _, code, _ = lm.link_step(params, state, msg, 1, np.zeros(6))
    if field == "torque":
        assert code == lm.OK
        np.testing.assert_array_equal(tau, [1.0, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0])
    else:
        assert code == lm.STATUS_NON_FINITE
    big = [1.5e308, 1.5e308, 0.0, 0.0, 0.0, 0.0, 0.0]  # finite, Σ = inf
    msg = _status(big, big, big)
    assert lm.check_status(params, msg, -1) == lm.OK
    q, v, tau, _, code, _ = lm.link_step(params, state, msg, 1, np.zeros(6))
    assert code == lm.OK
    np.testing.assert_array_equal(tau, big)
