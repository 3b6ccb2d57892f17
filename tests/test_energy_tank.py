"""``EnergyTank`` device under test against the core step (docs/design.md §Tank)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import (
    D0,
    DELTA,
    M0,
    NAN6,
    T0,
    TBAR,
    H,
    fix,
    out,
    tank,
    tick,
)

from drake_admittance import core
from drake_admittance.systems import NonFiniteInputError

# --- EnergyTank -----------------------------------------------------------------------


def test_tank_first_update_uses_m_minus_1_equal_m0():
    system = tank()
    context = system.CreateDefaultContext()
    assert out(system, context, "energy")[0] == T0
    assert out(system, context, "deficit")[0] == 0.0
    v = np.array([0.1, -0.2, 0.3, 0.4, -0.5, 0.6])
    m0 = M0 * 3.0  # anything: the first m is also m_{−1}, so no inertia change is booked
    d0 = D0 * 2.0
    fix(system, context, velocity=v, inertia=m0, damping=d0)
    tick(system, context)
    T1 = T0 + H * sum(d0[j] * v[j] ** 2 for j in range(6))
    assert out(system, context, "energy")[0] == pytest.approx(T1, rel=1e-12)
    # second tick: the remembered m_0, d_0 are the first inputs
    m1 = m0.copy()
    m1[3] += 0.2
    d1 = D0 * 5.0
    fix(system, context, inertia=m1, damping=d1)
    tick(system, context)
    T2 = T1 + H * sum(d0[j] * v[j] ** 2 for j in range(6)) - 0.5 * 0.2 * v[3] ** 2
    assert out(system, context, "energy")[0] == pytest.approx(T2, rel=1e-12)
    assert out(system, context, "deficit")[0] == 0.0


def test_tank_update_matches_core_step():
    rng = np.random.default_rng(10)
    system = tank()
    context = system.CreateDefaultContext()
    params = core.TankParams(T0, DELTA, TBAR, H)
    state = None
    hit_floor = False
    for _ in range(2000):
        v = rng.uniform(-1, 1, 6)
        m = M0 * rng.uniform(1, 4, 6)
        d = D0 * rng.uniform(1, 4, 6)
        if state is None:  # m_{−1} = m_0: the system takes them from its first inputs
            state = core.tank_initial_state(params, m, d)
        fix(system, context, velocity=v, inertia=m, damping=d)
        tick(system, context)
        state = core.tank_step(params, state, v, m.copy(), d.copy())
        assert out(system, context, "energy")[0] == pytest.approx(state.energy, rel=1e-12)
        assert out(system, context, "deficit")[0] == pytest.approx(state.deficit, rel=1e-12)
        hit_floor |= state.deficit > 0
    assert hit_floor


@pytest.mark.parametrize("port", ["velocity", "inertia", "damping"])
def test_tank_rejects_non_finite_inputs(port):
    system = tank()
    context = system.CreateDefaultContext()
    fix(system, context, velocity=np.ones(6), inertia=M0, damping=D0)
    fix(system, context, **{port: NAN6})
    with pytest.raises(NonFiniteInputError, match=f"'{port}'"):
        system.EvalUniquePeriodicDiscreteUpdate(context)
