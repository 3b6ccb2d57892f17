"""benchmarks/fixed_inertia.py: the constant-inertia scenario it runs is the one it claims."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import benchmark_module

from drake_admittance.scenario import load_scenario


def _module():
    return benchmark_module("fixed_inertia")


@pytest.mark.parametrize("m", [4.5, 20.0])
def test_the_constant_scenario_has_no_adaptation_and_keeps_d_over_m(m):
    base = load_scenario("unseen").controller
    c = _module().constant_scenario("unseen", m).controller
    assert c.adaptation is False
    assert list(c.nominal_inertia[3:]) == [m] * 3
    assert list(c.nominal_inertia[:3]) == list(base.nominal_inertia[:3])  # rotations untouched
    ratio = np.asarray(base.nominal_damping) / np.asarray(base.nominal_inertia)
    assert np.allclose(np.asarray(c.nominal_damping) / np.asarray(c.nominal_inertia), ratio)
    assert min(c.robust.max_inertia[3:]) >= m  # above the shipped 15 kg cap: raised with m
