"""Eq. (22)'s promise on every tick, for every strategy that raises inertia.

Each strategy runs inside the Drake-free controller (:mod:`drake_admittance.core.controller`:
admittance, tank and the strategy's detector and adapter, wired as the diagram wires them) on
randomized inputs: a hand's wrench within the adapter's documented bound ``|F_j| ≤ d_j Ẋ_j``
and a measured motion that departs from the reference by quiet stretches, oscillations at
random frequencies and amplitudes on random DOFs, steps and noise. At every tick the log must
keep :func:`drake_admittance.energy.adaptation_budget` — the increase decided at tick ``i``,
booked at ``v_{i+1}``, within ``T_i − δ`` less the increase not yet booked — and the tank
must end with no deficit. The inputs must reach every branch of the strategy's step
functions: :func:`test_the_inputs_reach_every_branch_of_each_step` measures it with
coverage.py and names any branch missed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from drake_admittance.core import adapter as ad
from drake_admittance.core import admittance as adm
from drake_admittance.core import controller as ctl
from drake_admittance.core import detector as det
from drake_admittance.core import robust_adapter as ra
from drake_admittance.core import scheduled as sch
from drake_admittance.core import tank as tk
from drake_admittance.energy import adaptation_budget

H = 1e-3
XD = np.array([3.0, 3.0, 3.0, 1.5, 1.5, 1.5])  # rad/s, m/s
XDD = 10.0 * XD  # rad/s², m/s²
DOF_SETS = [
    (False, False, False, True, False, False),
    (False, False, False, True, True, True),
    (False, False, True, True, False, False),
    (True, True, True, False, False, False),
]

#: every strategy that raises inertia, and how to build its controller
STRATEGIES = ("paper", "robust", "scheduled")


def controller_params(strategy: str, case: dict) -> ctl.ControllerParams:
    """The core controller of ``strategy`` with the constants drawn in ``case``."""
    active = case["active"]
    m0, d0 = case["m0"], case["d0"]
    eps, T0, delta, Tbar = case["eps"], case["T0"], case["delta"], case["Tbar"]
    admittance = adm.AdmittanceParams(H, active)
    tank = tk.TankParams(T0, delta, Tbar, H)
    detector = det.DetectorParams(eps, tuple(XD), tuple(XDD), tuple(d0 / m0), H, active)
    adapter = ad.AdapterParams(
        tuple(m0), tuple(d0), None, tuple(XD), tuple(case["m_bar"]), case["beta"], delta, H,
        active,
    )  # fmt: skip
    robust = None
    if strategy == "robust":
        robust = ra.RobustParams(
            tuple(m0), tuple(d0), tuple(XD), tuple(XDD), tuple(case["m_bar"]), case["beta"],
            delta, eps, H, active, max_inertia=tuple(case["m_max"]), **case["robust"],
        )  # fmt: skip
    if strategy == "scheduled":
        g = case["scheduled"]
        return sch.ScheduledParams(
            tuple(m0), tuple(d0), tuple(XD), tuple(XDD), tuple(case["m_bar"]), delta, eps,
            g["loop_lag"], tuple(case["m_max"]), H, active, case["beta"], g["margin"],
            g["estimator_time"], g["estimator_band"], g["return_acceleration"],
            g["probe_amplitude"], g["probe_frequency"], g["sensor_cutoff"], g["sensor_delay"],
            g.get("schedule", "inertia"),
        ), (admittance, tank)  # fmt: skip
    return ctl.ControllerParams(
        admittance, tank, detector, adapter, measurement_delay_ticks=case["delay"],
        robust=robust,
    )  # fmt: skip


class ScheduledLoop:
    """The ``scheduled`` strategy wired to the admittance and the tank as the diagram wires
    them (each updates at tick i from the values held at tick i), with the interface of
    :class:`drake_admittance.core.controller.AdmittanceController` that :func:`run` uses."""

    def __init__(self, params):
        self.p, (self.pa, self.pt) = params
        self.adm = adm.admittance_initial_state()
        self.sch = sch.scheduled_initial_state(self.p)
        self.tank = tk.tank_initial_state(self.pt, self.sch.inertia, self.sch.damping)
        self.state = self

    @property
    def output(self):
        from types import SimpleNamespace

        return SimpleNamespace(
            inertia=self.sch.inertia, reference_velocity=self.adm.velocity,
            reference_acceleration=self.adm.acceleration, tank_energy=self.tank.energy,
            deficit=self.tank.deficit,
        )  # fmt: skip

    def step(self, F, xd, xdd):
        a, t, s = self.adm, self.tank, self.sch
        self.adm = adm.admittance_step(self.pa, a, F, s.inertia, s.damping)
        self.tank = tk.tank_step(self.pt, t, a.velocity, s.inertia, s.damping)
        self.sch = sch.scheduled_step(self.p, s, a.velocity, a.acceleration, xd, xdd, t.energy,
                                      np.asarray(F, float), a.velocity)  # fmt: skip


def error_signal(case: dict, n: int) -> np.ndarray:
    """The measured motion's departure from the reference [m/s, rad/s] (n, 6): the case's
    segments one after the other, zero on inactive DOFs."""
    e = np.zeros((n, 6))
    i = 0
    for kind, ticks, dofs, amp, freq in case["segments"]:
        k = np.arange(min(ticks, n - i))
        if kind == "sine":
            e[i + k[:, None], dofs] = amp * np.sin(2 * math.pi * freq * k * H)[:, None]
        elif kind == "step":
            e[i + k[:, None], dofs] = amp
        elif kind == "noise":
            rng = np.random.default_rng(case["seed"] + i)
            e[i + k[:, None], dofs] = amp * rng.normal(size=(k.size, len(dofs)))
        i += k.size
        if i >= n:
            break
    return e * np.array(case["active"], dtype=float)


class SpendAudit:
    """Records what eq. (22)'s guarded spend granted on each tick (the budget function's
    returns: ``adapter._spend`` for ``paper``, ``guarded_increment`` in the robust module),
    so that a test can check that no inertia rose by more than it was granted: every
    increase is bought through the budget, however full the tank is."""

    def __init__(self, monkeypatch):
        self.granted = np.zeros(6)
        original_spend, original_guarded = ad._spend, ra.guarded_increment

        def spend(*args, **kw):
            out = original_spend(*args, **kw)
            if out is not None:
                self.granted = np.maximum(self.granted, np.array(out))
            return out

        def guarded(*args, **kw):
            out = original_guarded(*args, **kw)
            self.granted = np.maximum(self.granted, out)
            return out

        monkeypatch.setattr(ad, "_spend", spend)
        monkeypatch.setattr(ra, "guarded_increment", guarded)
        monkeypatch.setattr(sch, "guarded_increment", guarded)

    def take(self) -> np.ndarray:
        """The largest grant per DOF since the last call [kg·m², kg] (6,)."""
        g, self.granted = self.granted, np.zeros(6)
        return g


def run(strategy: str, case: dict, until=None, audit: SpendAudit | None = None) -> dict:
    """Drive the controller for the case's ticks; returns the log's arrays as a run has them
    (row ``n`` = the values of tick ``n`` before its update). ``until(state)`` on the
    controller's state after each tick ends the run early: its row count is the first tick
    for which it holds. With an ``audit`` the arrays hold ``granted`` (N, 6): what the budget
    granted on each tick."""
    p = controller_params(strategy, case)
    c = ScheduledLoop(p) if strategy == "scheduled" else ctl.AdmittanceController(p, np.zeros(3))
    n = case["ticks"]
    rng = np.random.default_rng(case["seed"])
    # the hand: a slow random push within |F_j| ≤ d0_j Ẋ_j, smoothed over ~50 ms
    raw = rng.uniform(-1.0, 1.0, size=(n, 6)) * case["d0"] * XD * case["force_scale"]
    F = np.zeros_like(raw)
    for j in range(1, n):
        F[j] = 0.95 * F[j - 1] + 0.05 * raw[j]
    e = error_signal(case, n)
    de = np.vstack([np.zeros((1, 6)), np.diff(e, axis=0) / H])
    rows = {k: [] for k in ("inertia", "reference_velocity", "tank_energy", "deficit")}
    granted = []
    for i in range(n):
        o = c.output
        rows["inertia"].append(o.inertia)
        rows["reference_velocity"].append(o.reference_velocity)
        rows["tank_energy"].append(o.tank_energy)
        rows["deficit"].append(o.deficit)
        c.step(F[i], o.reference_velocity - e[i], o.reference_acceleration - de[i])
        if audit is not None:
            granted.append(audit.take())
        if until is not None and until(c.state):
            break
    out = {k: np.array(v) for k, v in rows.items()}
    if audit is not None:
        out["granted"] = np.array(granted)
    return out


@st.composite
def cases(draw):
    """Constants and inputs: short times (the mechanisms act within a few hundred ticks),
    a small tank (the budget binds), a low or high ε."""
    active = draw(st.sampled_from(DOF_SETS))
    idx = [k for k in range(6) if active[k]]
    m0 = np.where(np.arange(6) < 3, 0.05, 0.5) * draw(st.floats(0.5, 3.0))
    rd = draw(st.floats(5.0, 20.0))
    delta = draw(st.floats(0.05, 0.5))
    Tbar = delta + draw(st.floats(0.2, 4.0))
    segs = []
    for _ in range(draw(st.integers(2, 7))):
        kind = draw(st.sampled_from(["quiet", "sine", "sine", "step", "noise"]))
        dofs = draw(st.lists(st.sampled_from(idx), min_size=1, max_size=len(idx), unique=True))
        segs.append((kind, draw(st.integers(20, 400)), dofs, draw(st.floats(0.001, 0.6)),
                     draw(st.floats(0.3, 12.0))))  # fmt: skip
    robust = dict(
        hold_off=draw(st.floats(0.0, 0.05)),
        step_ratio=draw(st.floats(1.5, 5.0)),
        component_time_constant=draw(st.floats(0.002, 0.03)),
        share_floor=draw(st.floats(0.05, 1.0)),
        dwell=draw(st.floats(0.0, 0.3)),
        heavy_dwell=draw(st.floats(0.0, 0.3)),
        return_acceleration=draw(st.floats(0.05, 2.0)),
        quiet_fraction=draw(st.floats(0.3, 1.5)),
        renewal_fraction=draw(st.floats(0.0, 1.0)),
        surge_ratio=draw(st.floats(1.0, 3.0)),
        surge_delay=draw(st.floats(0.0, 0.03)),
        peak_memory=draw(st.floats(0.05, 2.0)),
        sibling_fraction=draw(st.floats(0.0, 0.5)),
        persist_time=draw(st.floats(0.0, 0.1)),
        persist_fraction=draw(st.floats(0.0, 1.5)),
        restore_fraction=draw(st.floats(0.0, 1.5)),
        ring_fraction=draw(st.floats(0.0, 0.5)),
        onset_fraction=draw(st.floats(0.0, 0.8)),
        probe_time=draw(st.sampled_from([0.0, 0.005, 0.03])),
        wake_ratio=draw(st.floats(1.0, 3.0)),
        wake_fraction=draw(st.floats(0.0, 0.5)),
        wake_hold=draw(st.floats(0.0, 0.1)),
    )
    return dict(
        active=active, m0=m0, d0=rd * m0, eps=draw(st.floats(0.02, 2.0)),
        T0=delta + 10.0 ** draw(st.floats(-6.0, 0.0)) * (Tbar - delta), delta=delta, Tbar=Tbar,
        m_bar=m0 * draw(st.floats(0.5, 20.0)), m_max=m0 * draw(st.floats(1.5, 60.0)),
        beta=draw(st.floats(0.9, 1.0)), delay=draw(st.sampled_from([0, 1])),
        ticks=sum(s[1] for s in segs), segments=segs, seed=draw(st.integers(0, 2**31 - 1)),
        force_scale=draw(st.one_of(st.floats(0.0, 1.0), st.floats(1.0, 4.0))), robust=robust,
        scheduled=dict(
            loop_lag=(draw(st.floats(0.005, 0.05)), draw(st.floats(0.005, 0.05))),
            margin=draw(st.floats(1.0, 3.0)), estimator_time=draw(st.floats(0.02, 0.3)),
            estimator_band=draw(st.floats(1.0, 8.0)),
            return_acceleration=draw(st.floats(0.05, 2.0)),
            probe_amplitude=draw(st.sampled_from([0.0, 20e-6, 1e-3])),
            probe_frequency=draw(st.floats(8.0, 20.0)),
            sensor_cutoff=draw(st.sampled_from([0.0, 200.0])),
            sensor_delay=draw(st.integers(0, 3)),
            schedule=draw(st.sampled_from(["inertia", "damping"])),
        ),
    )  # fmt: skip


def check_promise(strategy: str, a: dict, case: dict) -> dict:
    """The per-tick budget and the tank's floor hold on the log ``a``.

    ``robust`` reads the wrench and books at the admittance's next velocity, so it keeps the
    promise for any wrench. ``paper``'s adapter has no wrench input: it keeps it while
    ``|F_j| ≤ d_j Ẋ_j`` (``force_scale ≤ 1``); beyond, only on the ticks where the speed does
    not cross ``Ẋ`` from below (eq. 22 applied as written there, see
    :mod:`drake_admittance.core.adapter`), and the tank may then have a deficit."""
    b = adaptation_budget(a, case["delta"])
    over = np.flatnonzero(b["cost"] - b["budget"] > 1e-9 * (1.0 + a["tank_energy"][:-1]))
    if strategy == "paper" and case["force_scale"] > 1.0:
        v = np.abs(a["reference_velocity"])
        crossing = np.any((v[1:] > XD) & (v[:-1] <= XD), axis=1)
        assert np.all(crossing[over]), over[~crossing[over]][:10]
        return b
    assert b["violations"] == 0, over[:10]
    assert np.all(a["tank_energy"] >= case["delta"]) and a["deficit"][-1] == 0.0
    return b


def check_bought(a: dict) -> None:
    """No DOF's inertia rose on a tick by more than that tick's budget granted it (to the
    rounding of ``m = m(0) + Δm'`` + s: a few ulps of ``m``)."""
    m = a["inertia"]
    rise = np.diff(m, axis=0)
    allowed = a["granted"][: rise.shape[0]]
    over = rise > allowed * (1.0 + 1e-12) + 1e-14 * np.abs(m[1:])
    assert not over.any(), np.argwhere(over)[:5]


@pytest.mark.slow
@pytest.mark.parametrize("strategy", STRATEGIES)
@settings(deadline=None, max_examples=40, suppress_health_check=[HealthCheck.too_slow,
          HealthCheck.function_scoped_fixture])  # fmt: skip
@given(case=cases())
def test_every_tick_stays_within_eq22s_budget(strategy, case, monkeypatch):
    """The log keeps the promise, and every rise of the inertia was granted by the budget
    on its tick (a rise outside it shows here even while the tank could pay for it)."""
    a = run(strategy, case, audit=SpendAudit(monkeypatch))
    check_promise(strategy, a, case)
    check_bought(a)


#: the step functions of each strategy: module → functions whose every branch the inputs
#: must reach
STEP_FUNCTIONS = {
    "paper": {ad: ("adapter_step", "_spend")},
    "robust": {
        ra: ("robust_step", "_event", "_climb", "budget", "event_gate", "band_gate",
             "no_step_held", "raised_ticks", "sibling_candidates", "below_cap",
             "largest_held_ratio", "ringing_candidates", "wake_candidates", "probe_level",
             "_probe", "event_candidates", "_held_and_slow", "_decayed", "raised_by_event"),
        ad: ("guarded_increment", "_spend"),
    },  # fmt: skip
    "scheduled": {sch: ("scheduled_step", "_lift", "_probe_fit", "_estimate_plain",
                        "_biquad"),
                  ad: ("guarded_increment", "_spend")},  # fmt: skip
}


def branch_coverage(drive) -> dict:
    """``{function: (missing lines, missing branches)}`` of every strategy's step functions
    (:data:`STEP_FUNCTIONS`) while ``drive()`` runs (coverage.py, branch mode), for the
    functions that missed any."""
    import json
    import tempfile

    coverage = pytest.importorskip("coverage")
    modules = {}
    for per_module in STEP_FUNCTIONS.values():
        for m, names in per_module.items():
            modules[m] = tuple(dict.fromkeys(modules.get(m, ()) + names))
    cov = coverage.Coverage(branch=True, data_file=None, include=[m.__file__ for m in modules])
    cov.start()
    try:
        drive()
    finally:
        cov.stop()
    with tempfile.TemporaryDirectory() as d:
        cov.json_report(outfile=f"{d}/c.json")
        report = json.loads(open(f"{d}/c.json").read())
    missed = {}
    for m, names in modules.items():
        (entry,) = [v for k, v in report["files"].items() if m.__file__.endswith(k)]
        for name in names:
            f = entry["functions"][name]
            if f["missing_lines"] or f["missing_branches"]:
                missed[f"{m.__name__}.{name}"] = (f["missing_lines"], f["missing_branches"])
    return missed


def _robust_case(**kw):
    """A robust case on x with the mechanisms' times short enough for a few hundred ticks."""
    robust = dict(hold_off=0.02, step_ratio=3.0, component_time_constant=0.01, share_floor=0.3,
                  dwell=0.1, heavy_dwell=0.0, return_acceleration=1.0, quiet_fraction=0.75,
                  renewal_fraction=0.9, surge_ratio=2.0, surge_delay=0.01, peak_memory=0.5,
                  sibling_fraction=0.15, persist_time=0.03, persist_fraction=1.0,
                  restore_fraction=1.0, ring_fraction=0.3, onset_fraction=0.4,
                  probe_time=0.05, wake_ratio=2.0, wake_fraction=0.1, wake_hold=0.03)  # fmt: skip
    case = _paper_case(eps=0.2, beta=0.98, T0=1.5, robust=robust, force_scale=0.3)
    case.update(kw)
    return case


def _wake_case(robust: dict) -> dict:
    """A robust case whose probe wakes (mechanism 13): quiet until the decay stops at its
    probe level, then a small 8 Hz error below ε."""
    quiet = _robust_case(force_scale=0.0, ticks=2000, robust=robust, segments=[
        ("sine", 100, [3], 0.1, 5.0), ("quiet", 1900, [3], 0.0, 1.0)])  # fmt: skip
    probing = run("robust", quiet, until=lambda s: s.robust.probe[3] > 0.0)
    probe_at = len(probing["inertia"])  # the tick the decay stops at the probe level
    assert probe_at < quiet["ticks"], "the quiet decay reaches its probe level"
    return _robust_case(force_scale=0.0, ticks=probe_at + 400, robust=robust, segments=[
        ("sine", 100, [3], 0.1, 5.0), ("quiet", probe_at - 99, [3], 0.0, 1.0),
        ("sine", 60, [3], 0.02, 8.0), ("quiet", 400, [3], 0.0, 1.0)])  # fmt: skip


def crafted_cases():
    """Inputs the random ones rarely reach, each built for one branch (``(strategy, case)``):
    a probe that wakes (:func:`_wake_case`, with and without mechanism 15's heavy dwell: the
    derandomized inputs change with hypothesis's version, so no branch may rest on them), an
    event the empty tank cannot pay with a sibling watching (nothing held within the dwell),
    the paper's adapter detecting at the tank's floor, and ``scheduled`` raising the damping
    instead of the inertia."""
    slow = dict(_robust_case()["robust"], dwell=0.3, heavy_dwell=0.2)  # 15 kg: a top rung
    wake = _wake_case(slow)
    light_wake = _wake_case(dict(slow, heavy_dwell=0.0))  # the same wake with no heavy dwell
    # mechanism 13 re-armed below its level: x decays past its probe, y's event restarts the
    # dwell (the probe re-arms), and at the dwell's end x must not be lifted to its level
    xyz = dict(active=DOF_SETS[1], force_scale=0.0, robust=slow)
    stepped = _robust_case(ticks=3000, segments=[("sine", 100, [3], 0.1, 5.0),
                           ("quiet", 2900, [3], 0.0, 1.0)], **xyz)  # fmt: skip
    below = run("robust", stepped, until=lambda s: s.robust.probe[3] == 0.0 and (
        s.robust.delta_inertia[3] < 0.5 * ra.probe_level(s_params(stepped), s.robust.held_step)[3]
    ))  # fmt: skip
    n = len(below["inertia"])
    assert n < stepped["ticks"], "x decays below its probe level"
    rearm = _robust_case(ticks=n + 900, segments=[("sine", 100, [3], 0.1, 5.0),
                         ("quiet", n - 99, [3], 0.0, 1.0), ("sine", 100, [4], 0.1, 5.0),
                         ("quiet", 800, [3], 0.0, 1.0)], **xyz)  # fmt: skip
    broke = _robust_case(T0=0.1 * (1 + 1e-13), force_scale=0.0, active=DOF_SETS[1], ticks=300,
                         segments=[("step", 300, [3], 0.5, 1.0)])  # fmt: skip
    floor = _paper_case(T0=0.1 * (1 + 1e-13), force_scale=0.0)
    # the damping schedule: a ringing on x that ψ sees raises d (and leaves m), then a fall
    base = _paper_case()
    damping = _paper_case(scheduled=dict(base["scheduled"], schedule="damping"))
    return [("robust", wake), ("robust", light_wake), ("robust", rearm), ("robust", broke),
            ("paper", floor), ("scheduled", damping)]  # fmt: skip


def s_params(case: dict) -> ra.RobustParams:
    """The robust strategy's constants of ``case``."""
    return controller_params("robust", case).robust


def _without_wrench():
    """``robust_step`` called without a wrench (its API allows it: no limit on the decay)."""
    case = _robust_case()
    p = controller_params("robust", case).robust
    s, z = ra.robust_initial_state(p), np.zeros(6)
    for i in range(400):
        e = np.zeros(6)
        e[3] = 0.3 * math.sin(2 * math.pi * 5.0 * i * H) if i < 100 else 0.0
        s = ra.robust_step(p, s, z, z, -e, z, 1.0)
    assert s.events >= 1 and s.inertia[3] < s.held_step[3] + p.m0[3]  # stepped, decaying


@pytest.mark.slow
def test_the_inputs_reach_every_branch_of_each_step(monkeypatch):
    """The random inputs (150 per strategy, derandomized) and :func:`crafted_cases`, under
    coverage.py: every line and branch of each strategy's step functions is reached, and
    every input keeps the promise, each rise bought through the budget. The strategies share
    the budget's helper (``adapter._spend``): its branches must be reached by the inputs of
    all of them."""
    from hypothesis import Phase

    def random_inputs(strategy):
        @settings(max_examples=150, derandomize=True, deadline=None, database=None,
                  phases=[Phase.generate], suppress_health_check=list(HealthCheck))  # fmt: skip
        @given(case=cases())
        def drive_one(case):
            a = run(strategy, case, audit=audit)
            check_promise(strategy, a, case)
            check_bought(a)

        drive_one()

    def drive():
        for strategy in STRATEGIES:
            random_inputs(strategy)
        for strategy, case in crafted_cases():
            a = run(strategy, case, audit=audit)
            check_promise(strategy, a, case)
            check_bought(a)
        _without_wrench()

    audit = SpendAudit(monkeypatch)

    missed = branch_coverage(drive)
    assert not missed, missed


def _paper_case(**kw):
    """A paper-strategy case with detections and a climbing inertia on x (ε low)."""
    case = dict(
        active=DOF_SETS[0], m0=np.where(np.arange(6) < 3, 0.05, 0.5),
        d0=np.where(np.arange(6) < 3, 0.5, 5.0), eps=0.1, T0=0.5, delta=0.1, Tbar=2.0,
        m_bar=np.full(6, 5.0), m_max=np.full(6, 50.0), beta=0.99, delay=0, ticks=600,
        segments=[("quiet", 100, [3], 0.0, 1.0), ("sine", 300, [3], 0.2, 6.0),
                  ("quiet", 200, [3], 0.0, 1.0)],
        seed=1, force_scale=0.8, robust={},
        scheduled=dict(loop_lag=(0.015, 0.015), margin=1.5, estimator_time=0.1,
                       estimator_band=4.0, return_acceleration=0.15, probe_amplitude=20e-6,
                       probe_frequency=13.0, sensor_cutoff=200.0, sensor_delay=3),
    )  # fmt: skip
    case.update(kw)
    return case


def test_the_budget_check_matches_a_plain_loop_and_the_tank_s_booking():
    """:func:`adaptation_budget` against a row-by-row Python loop over the same three
    arrays, and its cost against what the tank itself booked for the inertia one tick later
    (:func:`drake_admittance.energy.tank_booking`'s positive part)."""
    from drake_admittance.energy import tank_booking

    case = _paper_case()
    a = run("paper", case)
    m, v, T = a["inertia"], a["reference_velocity"], a["tank_energy"]
    b = adaptation_budget(a, case["delta"])
    assert np.any(b["cost"] > 0.0)  # the inertia rose
    previous = 0.0
    for i in range(len(T) - 1):
        cost = sum(0.5 * max(m[i + 1][j] - m[i][j], 0.0) * v[i + 1][j] ** 2 for j in range(6))
        assert b["cost"][i] == pytest.approx(cost, rel=1e-12, abs=1e-18)
        assert b["budget"][i] == pytest.approx(T[i] - case["delta"] - previous, rel=1e-12)
        previous = cost
    a_d = dict(a, damping=m * (case["d0"] / case["m0"]))
    draw = tank_booking(a_d)["adaptation_draw"]
    np.testing.assert_allclose(b["cost"], draw[1:], rtol=1e-12, atol=1e-18)


def test_the_budget_check_catches_an_unpaid_rise():
    """The same log with the inertia raised on one tick where the tank cannot pay."""
    case = _paper_case()
    a = {k: np.array(v) for k, v in run("paper", case).items()}
    assert adaptation_budget(a, case["delta"])["violations"] == 0
    i = int(np.argmax(np.abs(a["reference_velocity"][:, 3])))  # the fastest tick
    need = 2.0 * (a["tank_energy"][i - 1] - case["delta"]) / a["reference_velocity"][i, 3] ** 2
    a["inertia"][i:, 3] += 1.5 * need  # more than T − δ pays at v_i
    b = adaptation_budget(a, case["delta"])
    assert b["violations"] >= 1 and b["margin_min"] < 0.0
