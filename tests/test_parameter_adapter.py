"""``ParameterAdapter`` device under test against the core step and eq. (22)
(docs/design.md §Adapter).
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import (
    ALPHA,
    D0,
    DELTA,
    M0,
    MBAR,
    RD,
    TBAR,
    XD,
    H,
    adapter,
    fix,
    out,
    tick,
)

from drake_admittance import core
from drake_admittance.systems import NonFiniteInputError

# --- ParameterAdapter -----------------------------------------------------------------


def test_adapter_update_matches_core_step():
    rng = np.random.default_rng(12)
    system = adapter()
    context = system.CreateDefaultContext()
    assert np.array_equal(out(system, context, "inertia"), M0)
    assert np.array_equal(out(system, context, "damping"), D0)
    params = core.AdapterParams(M0, D0, ALPHA, XD, MBAR, 0.99, DELTA, H)
    state = core.adapter_initial_state(params)
    for _ in range(1000):
        flag = float(rng.random() < 0.3)
        T = float(rng.uniform(DELTA, TBAR))
        v = rng.uniform(-1.5, 1.5, 6) * XD
        fix(system, context, detected=flag, tank_energy=T, velocity=v)
        tick(system, context)
        state = core.adapter_step(params, state, flag > 0.5, T, v)
        assert np.allclose(out(system, context, "inertia"), state.inertia, rtol=1e-12, atol=0)
        assert np.allclose(out(system, context, "damping"), state.damping, rtol=1e-12, atol=0)
        assert np.allclose(
            out(system, context, "damping"),
            RD * out(system, context, "inertia"),
            rtol=1e-12,
            atol=0,
        )
    assert np.any(state.inertia > M0)


def test_adapter_first_detection_is_eq22_one_period_later():
    system = adapter()
    context = system.CreateDefaultContext()
    v = 0.5 * XD
    fix(system, context, detected=0.0, tank_energy=1.5, velocity=v)
    for _ in range(10):
        tick(system, context)
        assert np.array_equal(out(system, context, "inertia"), M0)
    fix(system, context, detected=1.0)
    tick(system, context)
    s = [min(2 * ALPHA[j] * (1.5 - DELTA) / XD[j] ** 2, MBAR[j]) for j in range(6)]
    assert np.allclose(out(system, context, "inertia") - M0, s, rtol=1e-9, atol=0)
    assert np.allclose(out(system, context, "damping"), RD * (M0 + s), rtol=1e-12, atol=0)


def test_adapter_disabled_holds_nominal_parameters():
    system = adapter(enabled=False)
    context = system.CreateDefaultContext()
    fix(system, context, detected=1.0, tank_energy=1.5, velocity=np.zeros(6))
    assert system.GetUniquePeriodicDiscreteUpdateAttribute() is None
    assert np.array_equal(out(system, context, "inertia"), M0)
    assert np.array_equal(out(system, context, "damping"), D0)


@pytest.mark.parametrize("port", ["detected", "tank_energy", "velocity"])
def test_adapter_rejects_non_finite_inputs(port):
    system = adapter()
    context = system.CreateDefaultContext()
    fix(system, context, detected=1.0, tank_energy=1.5, velocity=np.zeros(6))
    fix(system, context, **{port: np.full(system.GetInputPort(port).size(), np.nan)})
    with pytest.raises(NonFiniteInputError, match=f"'{port}'"):
        system.EvalUniquePeriodicDiscreteUpdate(context)
