"""Passivity of admittance + tank + adapter (docs/design.md §Energy), as hypothesis properties.

The core steps are wired in a Python loop exactly as docs/design.md §Conventions orders them (every
block updates
at tick ``i`` from the values held at tick ``i``) and stiffness-free: the wrench is a random
sequence obeying the adapter's documented assumption ``|F_j| ≤ d0_j Ẋ_j`` on active DOFs
(inactive DOFs get arbitrary, even huge, forces). At every tick ``n``::

    W_n = Σ_{k<n} h F_k·v_{k+1}      H_n = K_n + T_n      H_n − H_0 ≤ W_n + 1e-9 (1 + |W_n|)

and ``T ≥ δ``, ``deficit == 0`` exactly, ``m ≥ m(0)``, ``D = R_d M``. The last tests break the
tank (no inertia booking) and the adapter (plain eq. 22) to show the checks can fail.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from drake_admittance import core

SETTINGS = {"deadline": None, "suppress_health_check": [HealthCheck.too_slow]}


class SpecViolationError(AssertionError):
    pass


def run_loop(setup, forces, flags=None, detector=None, *, tank_step=None, adapter_step=None):
    """Run the closed loop and check docs/design.md §Energy at every tick; raise on the first miss.

    ``flags[i]`` is the detector's flag held at tick ``i`` (or, with ``detector=(params,
    measured_v, measured_a)``, the real detector runs and its flag at tick ``i`` is used).
    Returns a summary dict.
    """
    tank_step = tank_step or core.tank_step
    adapter_step = adapter_step or core.adapter_step
    h, m0, d0 = setup["h"], np.asarray(setup["m0"]), np.asarray(setup["d0"])
    pa = core.AdmittanceParams(h, setup["active"])
    pt = core.TankParams(setup["T0"], setup["delta"], setup["T_bar"], h)
    pp = core.AdapterParams(
        m0,
        d0,
        setup["alpha"],
        setup["x_dot"],
        setup["m_bar"],
        setup["beta"],
        setup["delta"],
        h,
        setup["active"],
    )
    Rd = [d0[j] / m0[j] for j in range(6)]
    adm = core.admittance_initial_state()
    tank = core.tank_initial_state(pt, m0, d0)
    ada = core.adapter_initial_state(pp)
    detected = False
    W = 0.0
    H0 = adm.kinetic_energy + tank.energy
    n_detect = 0
    max_rise = 0.0
    for i, F in enumerate(forces):
        if detector is None:
            detected = bool(flags[i])
        n_detect += detected
        adm_next = core.admittance_step(pa, adm, F, ada.inertia, ada.damping)
        tank_next = tank_step(pt, tank, adm.velocity, ada.inertia, ada.damping)
        ada_next = adapter_step(pp, ada, detected, tank.energy, adm.velocity)
        if detector is not None:
            params, mv, ma = detector
            _, detected = core.detection_index(params, adm.velocity, adm.acceleration, mv[i], ma[i])
        W += h * float(np.dot(F, adm_next.velocity))
        adm, tank, ada = adm_next, tank_next, ada_next
        n = i + 1
        if not tank.energy >= setup["delta"]:
            raise SpecViolationError(f"T < δ at tick {n}: {tank.energy!r}")
        if tank.deficit != 0.0:
            raise SpecViolationError(f"deficit at tick {n}: {tank.deficit!r}")
        Hn = adm.kinetic_energy + tank.energy
        if not Hn - H0 <= W + 1e-9 * (1 + abs(W)):
            raise SpecViolationError(
                f"passivity at tick {n}: H_n − H_0 = {Hn - H0!r} > W_n = {W!r}"
            )
        for j in range(6):
            if not ada.inertia[j] >= m0[j]:
                raise SpecViolationError(f"m < m(0) at tick {n}, DOF {j}")
            if not math.isclose(ada.damping[j], Rd[j] * ada.inertia[j], rel_tol=1e-12):
                raise SpecViolationError(f"D ≠ R_d M at tick {n}, DOF {j}")
            if not setup["active"][j] and (adm.velocity[j] != 0.0 or ada.inertia[j] != m0[j]):
                raise SpecViolationError(f"inactive DOF {j} moved or adapted at tick {n}")
        max_rise = max(max_rise, float(np.max(ada.inertia - m0)))
    return {
        "W": W,
        "H": adm.kinetic_energy + tank.energy,
        "detections": n_detect,
        "max_inertia_rise": max_rise,
        "T": tank.energy,
    }


# --- strategies -------------------------------------------------------------------------


@st.composite
def setups(draw):
    active = draw(st.lists(st.booleans(), min_size=6, max_size=6).filter(any))
    raw = draw(st.lists(st.floats(0.0, 1.0), min_size=6, max_size=6).filter(lambda w: sum(w) > 0.1))
    alpha = [w / math.fsum(raw) for w in raw]
    if abs(math.fsum(alpha) - 1.0) > 1e-12:  # pragma: no cover - rounding of the division
        alpha[int(np.argmax(alpha))] += 1.0 - math.fsum(alpha)
    delta = draw(st.floats(1e-3, 1.0))
    T_bar = delta * draw(st.floats(1.01, 100.0))
    T0 = delta + (T_bar - delta) * draw(st.floats(1e-3, 1.0))
    T0 = min(max(T0, math.nextafter(delta, math.inf)), T_bar)
    return {
        "h": draw(st.sampled_from([1e-3, 1e-3, 5e-4, 2e-3, 1e-2])),
        "active": tuple(active),
        "alpha": alpha,
        "m0": draw(st.lists(st.floats(0.01, 20.0), min_size=6, max_size=6)),
        "d0": draw(st.lists(st.floats(0.1, 200.0), min_size=6, max_size=6)),
        "x_dot": draw(st.lists(st.floats(0.05, 5.0), min_size=6, max_size=6)),
        "m_bar": draw(st.lists(st.floats(1e-3, 100.0), min_size=6, max_size=6)),
        "beta": draw(st.one_of(st.just(1.0), st.floats(0.5, 1.0, exclude_max=True))),
        "delta": delta,
        "T_bar": T_bar,
        "T0": T0,
    }


def bound(setup):
    return np.array(setup["d0"]) * np.array(setup["x_dot"])


def force_sequence(setup, pattern, seed, n):
    """Forces with |F_j| ≤ d0_j Ẋ_j on active DOFs, huge and arbitrary on inactive ones."""
    rng = np.random.default_rng(seed)
    b = bound(setup)
    if pattern == "uniform":
        u = rng.uniform(-1, 1, (n, 6))
    elif pattern == "bang-bang":  # the extremes, switching at random
        u = np.sign(rng.uniform(-1, 1, (n, 6)))
        u = np.repeat(u[::25], 25, axis=0)[:n]
    elif pattern == "constant":
        u = np.tile(rng.choice([-1.0, 1.0], 6), (n, 1))
    else:  # "sine", at random frequencies up to Nyquist
        f = rng.uniform(0.1, 0.5 / setup["h"], 6)
        u = np.sin(2 * np.pi * f * setup["h"] * np.arange(n)[:, None] + rng.uniform(0, 6, 6))
    u = np.clip(u, -1.0, 1.0)
    F = u * b
    inactive = ~np.array(setup["active"])
    F[:, inactive] = rng.normal(0, 1e4, (n, int(inactive.sum())))
    return F


PATTERNS = st.sampled_from(["uniform", "bang-bang", "constant", "sine"])
SEEDS = st.integers(0, 2**32 - 1)


# --- the properties ---------------------------------------------------------------------


@pytest.mark.slow
@settings(max_examples=120, **SETTINGS)
@given(setup=setups(), pattern=PATTERNS, seed=SEEDS, p=st.floats(0.0, 1.0), n=st.integers(20, 400))
def test_passive_with_random_detection_flags(setup, pattern, seed, p, n):
    forces = force_sequence(setup, pattern, seed, n)
    flags = np.random.default_rng(seed + 1).random(n) < p
    run_loop(setup, forces, flags)


@pytest.mark.slow
@settings(max_examples=80, **SETTINGS)
@given(
    setup=setups(),
    pattern=PATTERNS,
    seed=SEEDS,
    n=st.integers(20, 400),
    onset=st.floats(0.0, 1.0),
)
def test_passive_with_detection_on_every_tick(setup, pattern, seed, n, onset):
    """Consecutive detections from a random onset on (after the admittance has picked up
    speed): the case where eq. (22) alone would spend twice."""
    flags = np.arange(n) >= int(onset * n)
    run_loop(setup, force_sequence(setup, pattern, seed, n), flags)


@pytest.mark.slow
@settings(max_examples=60, **SETTINGS)
@given(
    setup=setups(),
    pattern=PATTERNS,
    seed=SEEDS,
    log_eps=st.floats(-3.0, 2.0),
    noise=st.floats(0.0, 3.0),
    n=st.integers(20, 400),
)
def test_passive_with_the_real_detector(setup, pattern, seed, log_eps, noise, n):
    rng = np.random.default_rng(seed + 2)
    Rd = np.array(setup["d0"]) / np.array(setup["m0"])
    x_dot = np.array(setup["x_dot"])
    x_ddot = x_dot * Rd * rng.uniform(0.5, 2.0, 6)
    det = core.DetectorParams(10.0**log_eps, x_dot, x_ddot, Rd, setup["h"], setup["active"])
    mv = rng.normal(0, noise, (n, 6)) * x_dot
    ma = rng.normal(0, noise, (n, 6)) * x_ddot
    run_loop(setup, force_sequence(setup, pattern, seed, n), detector=(det, mv, ma))


@pytest.mark.slow
@settings(max_examples=80, **SETTINGS)
@given(
    setup=setups(),
    u=arrays(np.float64, st.tuples(st.integers(1, 40), st.just(6)), elements=st.floats(-1.0, 1.0)),
    flags=st.lists(st.booleans(), min_size=40, max_size=40),
)
def test_passive_with_shrinkable_forces(setup, u, flags):
    """Forces drawn by hypothesis itself (short runs, so a failure shrinks to a small case)."""
    forces = u * bound(setup)
    forces[:, ~np.array(setup["active"])] = 0.0
    run_loop(setup, forces, flags)


def test_guarantee_holds_at_the_velocity_bound_for_long():
    """Deterministic worst case: force at the bound on one DOF, detections every tick."""
    setup = {
        "h": 1e-3,
        "active": (False, False, False, True, False, False),
        "alpha": [0, 0, 0, 1.0, 0, 0],
        "m0": [1.0] * 3 + [0.5, 1.0, 1.0],
        "d0": [1.0] * 3 + [5.0, 1.0, 1.0],
        "x_dot": [1.0] * 3 + [0.3, 1.0, 1.0],
        "m_bar": [100.0] * 6,
        "beta": 0.999,
        "delta": 0.05,
        "T_bar": 2.0,
        "T0": 1.0,
    }
    n = 5000
    forces = np.zeros((n, 6))
    forces[:, 3] = 5.0 * 0.3  # |F| = d0 Ẋ exactly
    out = run_loop(setup, forces, np.ones(n, bool))
    assert out["detections"] == n
    assert out["max_inertia_rise"] > 1.0  # the adapter really did spend
    assert out["T"] >= setup["delta"]


# --- the checks can fail ----------------------------------------------------------------


def tank_without_inertia_booking(params, state, velocity, inertia, damping):
    """A broken tank: stores dissipation but books no inertia change."""
    same = state._replace(previous_inertia=np.asarray(inertia))
    return core.tank_step(params, same, velocity, inertia, damping)


def adapter_plain_eq22(params, state, detected, tank_energy, velocity):
    """A broken adapter: eq. (22) on every detection, ignoring the unpaid increase and |v|."""
    if detected:
        s = np.minimum(
            params.spend_gain * (tank_energy - params.min_energy) / params.x_dot_bound**2,
            params.m_bar,
        )
    else:
        s = np.zeros(6)
    dm = params.forgetting_factor * state.delta_inertia + s
    m = params.m0 + dm
    return core.AdapterState(dm, m, params.damping_ratio * m, state.inertia)


WORST = {
    "h": 1e-3,
    "active": (False, False, False, True, False, False),
    "alpha": [0, 0, 0, 1.0, 0, 0],
    "m0": [1.0] * 3 + [0.5, 1.0, 1.0],
    "d0": [1.0] * 3 + [5.0, 1.0, 1.0],
    "x_dot": [1.0] * 3 + [0.3, 1.0, 1.0],
    "m_bar": [100.0] * 6,
    "beta": 0.99,
    "delta": 0.05,
    "T_bar": 2.0,
    "T0": 1.0,
}


def _push(n=500):
    forces = np.zeros((n, 6))
    forces[:, 3] = 1.5
    flags = np.zeros(n, bool)
    flags[200:] = True
    return forces, flags


def test_correct_loop_passes_the_worst_case():
    forces, flags = _push()
    run_loop(WORST, forces, flags)


def test_tank_that_books_no_inertia_change_violates_passivity():
    forces, flags = _push()
    with pytest.raises(SpecViolationError, match="passivity"):
        run_loop(WORST, forces, flags, tank_step=tank_without_inertia_booking)


def test_plain_eq22_on_consecutive_detections_gives_a_deficit():
    forces, flags = _push()
    with pytest.raises(SpecViolationError, match="deficit"):
        run_loop(WORST, forces, flags, adapter_step=adapter_plain_eq22)


def test_hypothesis_finds_the_broken_tank():
    """The property test machinery itself reports the broken tank (no shrinking, for speed)."""

    @settings(max_examples=200, phases=[Phase.generate], database=None, **SETTINGS)
    @given(setup=setups(), pattern=PATTERNS, seed=SEEDS, n=st.integers(50, 200))
    def prop(setup, pattern, seed, n):
        run_loop(
            setup,
            force_sequence(setup, pattern, seed, n),
            np.ones(n, bool),
            tank_step=tank_without_inertia_booking,
        )

    with pytest.raises(SpecViolationError):
        prop()


# --- beyond the assumption |F_j| ≤ d0_j Ẋ_j (core/adapter.py's docstring) -------------------


def _crossing_tick(setup, force):
    """First tick k with v_k ≤ Ẋ < v_{k+1} on DOF 3 under a constant force, no adaptation."""
    m, d, h, xd = setup["m0"][3], setup["d0"][3], setup["h"], setup["x_dot"][3]
    v = 0.0
    for k in range(100_000):
        v_next = (m * v + h * force) / (m + h * d)
        if v <= xd < v_next:
            return k
        v = v_next
    raise AssertionError("no crossing")  # pragma: no cover


def test_detection_on_the_crossing_tick_above_the_assumption_shows_a_deficit():
    """The documented limit: eq. (22) is used while |v_i| ≤ Ẋ, so a wrench above d Ẋ can
    overdraw on the tick where v crosses Ẋ; the deficit makes it visible."""
    force = 1.5 * WORST["d0"][3] * WORST["x_dot"][3]
    k = _crossing_tick(WORST, force)
    n = k + 50
    forces = np.zeros((n, 6))
    forces[:, 3] = force
    flags = np.zeros(n, bool)
    flags[k] = True
    with pytest.raises(SpecViolationError, match=f"deficit at tick {k + 2}"):
        run_loop(WORST, forces, flags)
    flags[k] = False  # the same run one tick later is covered by the margin κ
    flags[k + 1] = True
    run_loop(WORST, forces, flags)


@pytest.mark.parametrize("factor", [1.5, 5.0, 20.0])
def test_velocity_margin_covers_detections_above_the_bound(factor):
    force = factor * WORST["d0"][3] * WORST["x_dot"][3]
    k = _crossing_tick(WORST, force)
    n = k + 2000
    forces = np.zeros((n, 6))
    forces[:, 3] = force
    flags = np.arange(n) > k  # detections on every tick once |v| > Ẋ
    out = run_loop(WORST, forces, flags)
    assert out["max_inertia_rise"] > 1.0
