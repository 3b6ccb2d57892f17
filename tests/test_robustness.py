"""Randomized whole-loop robustness (issue 7): short random stiffness schedules, hand motions,
noise seeds and (sometimes) one sensor fault. Whatever the human does, the controller's port
stays passive (docs/design.md §Energy: margin ≥ −1e-9 (1 + |W|)), the tank never runs a deficit,
and no
logged array holds a non-finite value.

Budget for CI: 5 examples, each ≤ 2 s simulated (≈ 2–4 s wall each), no deadline.
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from drake_admittance.core.passivity import PASSIVITY_TOLERANCE
from drake_admittance.scenario import (
    Episode,
    FaultEvent,
    HandMotion,
    SensorFaults,
    load_scenario,
    with_overrides,
)
from drake_admittance.simulation import run_scenario

X = 3  # the translational x DOF, fig2's active DOF


def _x(v: float) -> list[float]:
    return [0.0, 0.0, 0.0, float(v), 0.0, 0.0]


episodes = st.builds(
    Episode,
    start=st.floats(0.1, 1.5),
    ramp_up=st.floats(0.02, 0.3),
    hold=st.floats(0.05, 0.8),
    ramp_down=st.floats(0.02, 0.5),
)


@st.composite
def motions(draw):
    n = draw(st.integers(1, 3))
    return HandMotion(
        amplitudes=[_x(draw(st.floats(0.0, 0.08))) for _ in range(n)],
        frequencies=[draw(st.floats(0.1, 1.5)) for _ in range(n)],
        phases=[draw(st.floats(0.0, 2 * math.pi)) for _ in range(n)],
        ramp_in=draw(st.floats(0.0, 0.5)),
    )


faults = st.one_of(
    st.none(),
    st.builds(
        FaultEvent,
        kind=st.sampled_from(["spike", "nan", "frozen", "bias"]),
        start=st.floats(0.2, 1.5),
        duration=st.floats(0.0, 0.3),
        magnitude=st.floats(-300.0, 300.0),
    ),
)


@st.composite
def scenarios(draw):
    k_relaxed = draw(st.floats(100.0, 400.0))
    fault = draw(faults)
    return with_overrides(
        load_scenario("fig2"),
        duration=draw(st.floats(1.0, 2.0)),
        **{
            "human.relaxed_stiffness": _x(k_relaxed),
            "human.stiff_stiffness": _x(draw(st.floats(k_relaxed, 3000.0))),
            "human.relaxed_damping": _x(draw(st.floats(5.0, 20.0))),
            "human.stiff_damping": _x(draw(st.floats(20.0, 60.0))),
            "human.episodes": draw(st.lists(episodes, max_size=2)),
            "human.motion": draw(motions()),
            "sensor.seed": draw(st.integers(0, 2**31 - 1)),
            "faults": SensorFaults(events=[] if fault is None else [fault]),
        },
    )


@pytest.mark.slow
@settings(
    max_examples=5,
    deadline=None,
    derandomize=False,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(scenario=scenarios())
def test_random_humans_keep_the_loop_passive_finite_and_deficit_free(scenario):
    r = run_scenario(scenario, progress=False)
    a, m = r.arrays, r.metrics
    assert m["completed"], m["error"]
    assert a["t"][-1] == pytest.approx(scenario.duration, abs=2 * scenario.controller.period)
    for key, value in a.items():
        if np.asarray(value).dtype.kind in "fi":
            assert np.isfinite(value).all(), key
    W = a["port_work"]
    margin = a["passivity_margin"]
    worst = float(np.min(margin + PASSIVITY_TOLERANCE * (1 + np.abs(W))))
    assert worst >= 0.0, f"passivity margin {margin.min():.3e} J below −tol"
    assert (a["deficit"] == 0.0).all()
    # the admittance never saw more than the guard's bound
    assert np.abs(a["wrench"][:, X]).max() <= scenario.controller.wrench_limit[X]
