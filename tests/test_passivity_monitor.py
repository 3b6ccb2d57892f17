"""PassivityMonitor (docs/design.md §Energy): device under test with fixed inputs, then the whole
loop.

Device under test: a default context, ``FixValue`` sequences on the four inputs and
``EvalUniquePeriodicDiscreteUpdate`` ticks; the outputs must be ``W_n = Σ_{k<n} h F_k·v_{k+1}``,
``H_n = K_n + T_n`` and ``W_n − (H_n − H_0)`` with ``H_0`` latched at the first update.
Whole loop: short runs of every shipped scenario, with and without adaptation (conftest's
``short_run``, shared with test_closed_loop), whose logged arrays must reproduce docs/design.md
§Energy from the other arrays and stay passive at every tick; and a deliberately broken tank
that the monitor must catch.
"""

import math

import numpy as np
import pytest
from conftest import SHORT_RUN, fix, out1, short_run, tick

from drake_admittance.core import tank as tank_core
from drake_admittance.core.passivity import PASSIVITY_TOLERANCE
from drake_admittance.energy import port_energy_balance
from drake_admittance.scenario import load_scenario, shipped_scenarios, with_overrides
from drake_admittance.simulation import run_scenario
from drake_admittance.systems import PassivityMonitor

H = 1e-3


# --- device under test ------------------------------------------------------------------


def test_ports_and_no_feedthrough_from_the_wrench():
    mon = PassivityMonitor(H)
    assert [mon.get_input_port(i).get_name() for i in range(mon.num_input_ports())] == [
        "wrench",
        "velocity",
        "kinetic_energy",
        "tank_energy",
    ]
    assert [mon.GetInputPort(n).size() for n in ("wrench", "velocity")] == [6, 6]
    for name in ("port_work", "storage", "margin"):
        port = mon.GetOutputPort(name)
        assert port.size() == 1
        # F_n only enters W_{n+1}: the wrench never feeds an output through
        assert not mon.HasDirectFeedthrough(
            mon.GetInputPort("wrench").get_index(), port.get_index()
        )
    assert mon.get_port_work_output_port().get_name() == "port_work"
    assert mon.get_storage_output_port().get_name() == "storage"
    assert mon.get_margin_output_port().get_name() == "margin"


def test_before_the_first_update_work_and_margin_are_zero():
    mon = PassivityMonitor(H)
    ctx = mon.CreateDefaultContext()
    fix(mon, ctx, wrench=np.ones(6), velocity=np.full(6, 2.0), kinetic_energy=0.3, tank_energy=2)
    assert out1(mon, ctx, "port_work") == 0.0  # W_0 = 0 (F_{−1} = 0)
    assert out1(mon, ctx, "storage") == pytest.approx(2.3, abs=1e-15)
    assert out1(mon, ctx, "margin") == 0.0  # H_0 is the storage now


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fixed_value_sequence_reproduces_spec_section_4(seed):
    rng = np.random.default_rng(seed)
    n_ticks = 200
    F = rng.normal(0.0, 5.0, (n_ticks, 6))
    v = rng.normal(0.0, 0.3, (n_ticks, 6))
    K = rng.uniform(0.0, 0.5, n_ticks)
    T = rng.uniform(0.1, 4.0, n_ticks)
    mon = PassivityMonitor(H)
    ctx = mon.CreateDefaultContext()
    W_ref = 0.0
    for n in range(n_ticks):
        fix(mon, ctx, wrench=F[n], velocity=v[n], kinetic_energy=K[n], tank_energy=T[n])
        if n > 0:
            W_ref = math.fsum(H * float(np.dot(F[k], v[k + 1])) for k in range(n))
        W = out1(mon, ctx, "port_work")
        assert W == pytest.approx(W_ref, rel=1e-12, abs=1e-15), n
        storage = out1(mon, ctx, "storage")
        assert storage == pytest.approx(K[n] + T[n], rel=1e-15)
        # H_0 = K_0 + T_0, latched by the first update: later inputs do not move it
        H0 = K[0] + T[0]
        assert out1(mon, ctx, "margin") == pytest.approx(W - (storage - H0), rel=1e-12, abs=1e-14)
        tick(mon, ctx)


def test_port_work_reads_the_velocity_of_the_current_tick():
    """W_n = W_{n−1} + h F_{n−1}·v_n: the last term uses the velocity input at tick n."""
    mon = PassivityMonitor(H)
    ctx = mon.CreateDefaultContext()
    F0 = np.array([0, 0, 0, 4.0, 0, 0])
    fix(mon, ctx, wrench=F0, velocity=np.zeros(6), kinetic_energy=0, tank_energy=1)
    tick(mon, ctx)
    fix(mon, ctx, wrench=np.zeros(6), velocity=[0, 0, 0, 0.5, 0, 0])
    assert out1(mon, ctx, "port_work") == pytest.approx(H * 4.0 * 0.5, rel=1e-15)
    fix(mon, ctx, velocity=[0, 0, 0, -0.25, 0, 0])  # same tick, other v_1
    assert out1(mon, ctx, "port_work") == pytest.approx(-H * 4.0 * 0.25, rel=1e-15)


def test_initial_storage_is_latched_at_the_first_update():
    mon = PassivityMonitor(H)
    ctx = mon.CreateDefaultContext()
    fix(mon, ctx, wrench=np.zeros(6), velocity=np.zeros(6), kinetic_energy=0.0, tank_energy=2.0)
    tick(mon, ctx)
    fix(mon, ctx, tank_energy=3.5)  # storage grew by 1.5 J with no work: a violation
    assert out1(mon, ctx, "storage") == 3.5
    assert out1(mon, ctx, "margin") == pytest.approx(-1.5, abs=1e-15)
    tick(mon, ctx)
    fix(mon, ctx, tank_energy=1.0)  # the latch stays at 2 J
    assert out1(mon, ctx, "margin") == pytest.approx(1.0, abs=1e-15)


def test_period_scales_the_work():
    for h in (1e-3, 4e-3):
        mon = PassivityMonitor(h)
        ctx = mon.CreateDefaultContext()
        fix(mon, ctx, wrench=np.full(6, 1.0), velocity=np.zeros(6), kinetic_energy=0, tank_energy=1)
        ctx.SetDiscreteState(mon.EvalUniquePeriodicDiscreteUpdate(ctx))
        fix(mon, ctx, velocity=np.full(6, 1.0))
        assert out1(mon, ctx, "port_work") == pytest.approx(6.0 * h, rel=1e-15)


# --- whole loop ---------------------------------------------------------------------------


CASES = [(name, adapt) for name in sorted(shipped_scenarios()) for adapt in (True, False)]


@pytest.mark.slow
@pytest.mark.parametrize(("name", "adaptation"), CASES)
def test_logged_arrays_reproduce_spec_section_4(name, adaptation):
    r = short_run(name, adaptation)
    a, h = r.arrays, r.scenario.controller.period
    assert r.metrics["completed"], r.metrics["error"]
    ref = port_energy_balance(a, h)
    # W from the wrench and reference_velocity rows, H = K + T, margin = W − (H − H_0)
    np.testing.assert_allclose(a["port_work"], ref["port_work"], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(a["passivity_margin"], ref["margin"], rtol=1e-12, atol=1e-13)
    assert a["port_work"][0] == 0.0 and a["passivity_margin"][0] == 0.0
    assert a["port_work"][-1] > 0.0, "the human must have done work on the port"


@pytest.mark.slow
@pytest.mark.parametrize(("name", "adaptation"), CASES)
def test_margin_is_non_negative_at_every_tick(name, adaptation):
    r = short_run(name, adaptation)
    a, m = r.arrays, r.metrics
    tol = PASSIVITY_TOLERANCE * (1.0 + np.abs(a["port_work"]))
    bad = np.flatnonzero(a["passivity_margin"] < -tol)
    assert bad.size == 0, f"margin < −tol at t = {a['t'][bad[:5]]}"
    assert m["passivity_violations"] == 0
    # the minimum leaves out n = 0 (0 by definition) and the untouched ticks before the
    # delayed wrench arrives (W_n = 0, H_n = H_0: 0 too)
    H = a["kinetic_energy"] + a["tank_energy"]
    touched = (a["port_work"] != 0) | (H != H[0])
    touched[0] = False
    assert m["passivity_margin_min"] == pytest.approx(float(a["passivity_margin"][touched].min()))
    assert m["deficit"] == 0.0
    assert m["tank_min"] >= r.scenario.controller.min_energy


@pytest.mark.slow
def test_adaptation_is_paid_by_the_tank_in_fig2():
    """The adaptive fig2 run does raise the inertia (so the passivity check above covers
    inertia changes); the fixed run keeps m(0)."""
    a = short_run("fig2", True).arrays
    j = int(np.flatnonzero(a["active_dofs"])[0])
    assert a["inertia"][:, j].max() > a["inertia"][0, j] * 1.5
    fixed = short_run("fig2", False).arrays
    assert np.all(fixed["inertia"] == fixed["inertia"][0])


@pytest.mark.slow
def test_monitor_catches_a_tank_that_books_no_inertia_change(monkeypatch):
    """A tank that never pays for the adapter's inertia increases lets the admittance's
    kinetic energy grow from nothing: the monitor must report it."""
    honest = tank_core.tank_step

    def free_inertia(params, state, velocity, inertia, damping):
        # book as if the inertia had not changed, then remember the new one
        nxt = honest(params, state, velocity, state.previous_inertia.copy(), damping)
        return nxt._replace(previous_inertia=inertia)

    monkeypatch.setattr(tank_core, "tank_step", free_inertia)
    s = with_overrides(load_scenario("fig2"), duration=SHORT_RUN["fig2"])
    r = run_scenario(s, progress=False)
    a, m = r.arrays, r.metrics
    tol = PASSIVITY_TOLERANCE * (1.0 + np.abs(a["port_work"]))
    assert m["passivity_violations"] > 0
    assert m["passivity_margin_min"] < -1e-3  # ~0.1 J of kinetic energy created from nothing
    assert np.any(a["passivity_margin"] < -tol)
    # the monitor's figure is still exactly docs/design.md §Energy of the logged rows
    ref = port_energy_balance(a, r.scenario.controller.period)
    np.testing.assert_allclose(a["passivity_margin"], ref["margin"], rtol=1e-12, atol=1e-13)
    # before the first inertia change nothing is wrong
    first = np.flatnonzero(np.any(np.diff(a["inertia"], axis=0) != 0, axis=1))[0]
    assert np.all(a["passivity_margin"][: first + 1] >= -tol[: first + 1])
