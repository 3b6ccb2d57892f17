"""``drake-admittance identify``: the rate measurement, the search for σ = 0 and the fit on
synthetic data with a known answer; the scenario it writes; a slow closed-loop test that a
slower, more delayed position loop gets a larger lag than the shipped one."""

import dataclasses
import json
import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from drake_admittance import cli
from drake_admittance import identify as ident
from drake_admittance.scenario import RobotParams, load_scenario, with_overrides

H = 1e-3  # s


def damped(sigma, f, phase=0.0, t_end=1.2, onset=0.07, amplitude=0.02, extra=None):
    """A kick response: ``amplitude · e^{σ(t − onset)} sin(2πf(t − onset) + phase)`` [m/s]
    from ``onset`` [s], zero before; ``extra(t)`` added (a faster mode)."""
    t = np.arange(0.0, t_end, H)
    tau = t - onset
    v = np.where(tau >= 0, amplitude * np.exp(sigma * tau) * np.sin(2 * np.pi * f * tau + phase), 0)
    if extra is not None:
        v = v + np.where(tau >= 0, extra(tau), 0.0)
    return t, v


# --- the rate of one run ------------------------------------------------------------------


@settings(max_examples=60, deadline=None)
@given(
    sigma=st.floats(-5.0, 1.0),
    f=st.floats(2.3, 9.0),
    phase=st.floats(0.0, 2 * math.pi),
)
@example(sigma=-4.625, f=2.3125, phase=2.25)  # a broad spectrum peaking at its 1 Hz floor
@example(sigma=-5.0, f=2.375, phase=2.0)
def test_rate_of_a_damped_sinusoid_is_its_exponent(sigma, f, phase):
    # the measured worst case over this range is 5e-3 1/s (1500 draws; peaks sampled at 1 ms);
    # near σ = 0, 0.01 1/s moves m_crit by 0.3 % on the LWR 4+ loop (dσ/d ln m ≈ −3.5 1/s)
    t, v = damped(sigma, f, phase)
    r = ident.oscillation_rate(t, v, 0.17)
    assert r["rate"] == pytest.approx(sigma, abs=0.01)
    assert r["frequency"] == pytest.approx(f, rel=0.03)
    assert r["peaks"] >= 3
    assert r["log_rms"] < 1e-2


def test_rate_ignores_a_fast_transient_and_a_highpass_would_not():
    fast = lambda tau: 0.02 * np.exp(-60 * tau) * np.sin(2 * np.pi * 25 * tau)  # noqa: E731
    for sigma in (-1.0, 0.0, 1.0):
        t, v = damped(sigma, 2.4, extra=fast)
        assert ident.oscillation_rate(t, v, 0.17)["rate"] == pytest.approx(sigma, abs=0.01)
    # the project's high-passed envelope bends a 1 s record's log slope (why it is not used)
    from drake_admittance.envelope import oscillation_envelope

    t, v = damped(0.0, 2.4)
    e = oscillation_envelope(H, v, cutoff=1.2, window=1 / 2.4)
    sel = (t > 0.5) & (t < 1.0)
    assert abs(np.polyfit(t[sel], np.log(e[sel]), 1)[0]) > 0.2


def test_rate_saturates_to_infinity_when_the_cap_comes_at_once():
    t, v = damped(12.0, 3.0)
    assert ident.oscillation_rate(t, v, 0.17)["rate"] == math.inf
    t, v = damped(-60.0, 3.0)
    assert ident.oscillation_rate(t, v, 0.17)["rate"] == -math.inf


def test_rate_stops_at_the_cap():
    # grows 20 → 100 mm/s within the record: the fit uses only the peaks below the cap
    t, v = damped(3.0, 6.0, t_end=1.2)
    r = ident.oscillation_rate(t, v, 0.17, cap_mm_s=100.0)
    assert r["rate"] == pytest.approx(3.0, abs=0.01)
    assert r["peak_mm_s"] > 100.0
    assert 0.17 + r["span"] < 0.07 + math.log(5.0) / 3.0 + 1e-3


def test_rate_of_a_silent_or_broken_signal_is_nan():
    t = np.arange(0, 1.0, H)
    assert math.isnan(ident.oscillation_rate(t, np.zeros_like(t), 0.2)["rate"])
    t, v = damped(0.0, 3.0)
    v[600] = np.nan
    assert math.isnan(ident.oscillation_rate(t, v, 0.17)["rate"])


def test_dominant_frequency():
    t, v = damped(-1.0, 4.3)
    assert ident.dominant_frequency(t[100:], v[100:]) == pytest.approx(4.3, rel=0.01)
    # zero crossings are half a period apart however fast the oscillation decays
    t, v = damped(-8.0, 2.3, phase=1.0)
    assert ident.zero_crossing_frequency(t[100:], v[100:]) == pytest.approx(2.3, rel=1e-3)
    assert ident.dominant_frequency(t[100:], v[100:]) == pytest.approx(2.3, rel=0.03)
    assert math.isnan(ident.zero_crossing_frequency(t, np.ones_like(t)))


# --- the search for σ = 0 -----------------------------------------------------------------


def _search(sigma_of_m, guess, max_runs=12):
    """Drive next_inertia like find_critical_inertia does (two first, then one per round)."""
    samples = []
    while len(samples) < max_runs:
        m = ident.next_inertia(samples, guess)
        if m is None:
            break
        ms = [m, m * ident.BRACKET_FACTOR**2] if not samples else [m]
        samples += [(x, sigma_of_m(x)) for x in ms]
    return samples, ident.critical_inertia(samples)


@pytest.mark.parametrize("guess_factor", [0.2, 0.7, 1.0, 1.4, 6.0])
def test_search_finds_the_zero_of_a_monotone_rate(guess_factor):
    m_crit = 3.7  # kg; σ falls 3.5 1/s per e-fold of m, bends a little (as measured)
    sigma = lambda m: -3.5 * math.log(m / m_crit) - 0.4 * math.log(m / m_crit) ** 2  # noqa: E731
    samples, m = _search(sigma, guess_factor * m_crit)
    assert m == pytest.approx(m_crit, rel=0.01)
    if guess_factor in (0.7, 1.0, 1.4):  # a guess within ×/÷ 1.5: bracketed at once
        assert len(samples) <= ident.MAX_RUNS


def test_search_treats_infinite_and_nan_growth_as_unstable():
    m_crit = 0.8
    sigma = lambda m: math.inf if m < 0.5 else (math.nan if m < 0.6 else -2 * math.log(m / m_crit))  # noqa: E731
    _, m = _search(sigma, 0.3)
    assert m == pytest.approx(m_crit, rel=0.02)


def test_critical_inertia_needs_a_bracket():
    assert math.isnan(ident.critical_inertia([(1.0, 1.0), (2.0, 0.5)]))
    assert math.isnan(ident.critical_inertia([(1.0, -1.0), (2.0, -0.5)]))
    assert ident.critical_inertia([(1.0, 1.0), (4.0, -1.0)]) == pytest.approx(2.0)


# --- the fit ------------------------------------------------------------------------------


def test_fit_recovers_the_lag_of_exact_data():
    K = np.array([500.0, 1000.0, 2000.0, 5000.0])
    T, R, D = 0.0213, 10.0, 5.0
    fit = ident.fit_lag(K, (K * T - D) / R, R, D)
    assert fit["lag"] == pytest.approx(T, rel=1e-12)
    assert fit["max_relative"] < 1e-12


def test_fit_reports_its_error():
    rng = np.random.default_rng(3)
    K = np.geomspace(500, 5000, 6)
    T, R = 0.02, np.array([10.0, 5.0, 10.0, 5.0, 10.0, 5.0])
    noise = rng.uniform(-0.05, 0.05, K.size)
    m = K * T / R * (1 + noise)
    fit = ident.fit_lag(K, m, R, 0.0)
    assert fit["lag"] == pytest.approx(T, rel=0.05)
    rel = np.array(fit["relative_residual"])
    assert fit["max_relative"] == pytest.approx(np.max(np.abs(rel)))
    assert fit["rms_relative"] == pytest.approx(np.sqrt(np.mean(rel**2)))
    assert 0.01 < fit["max_relative"] < 0.1
    # least squares: no other T has a smaller sum of squared relative residuals
    for dT in (-1e-4, 1e-4):
        other = 1 - K * (fit["lag"] + dT) / (R * m)
        assert np.sum(other**2) > np.sum(rel**2)


def test_fit_leaves_out_unmeasured_points():
    fit = ident.fit_lag([1000.0, 2000.0], [2.0, math.nan], 10.0, 0.0)
    assert fit["points"] == 1 and fit["lag"] == pytest.approx(0.02)
    with pytest.raises(ValueError, match="m_crit"):
        ident.fit_lag([1000.0], [math.nan], 10.0, 0.0)


def test_series_fit_recovers_the_loop_stiffness():
    K = np.array([5.0, 10.0, 20.0, 40.0, 80.0])
    T, Kp, R = 0.022, 78.0, 10.0
    fit = ident.fit_series_lag(K, T * K * Kp / (K + Kp) / R, R)
    assert fit["lag"] == pytest.approx(T, rel=0.02)
    assert fit["loop_stiffness"] == pytest.approx(Kp, rel=0.05)
    assert fit["max_relative"] < 0.01
    plain = ident.fit_series_lag(K, T * K / R, R)
    assert plain["loop_stiffness"] > 1e3 * K.max() and plain["lag"] == pytest.approx(T)


def test_holding_range_is_the_longest_run_within_tolerance():
    Ks = [1, 2, 3, 4, 5]
    rel = [[0.3], [0.05, -0.02], [0.08], [0.2], [0.01]]
    assert ident._holding_range(Ks, rel) == [2, 3]
    assert ident._holding_range(Ks, [[0.5]] * 5) is None
    # NaN: not measured at that damping ratio, does not break the run
    assert ident._holding_range(Ks, [[0.3], [0.05, math.nan], [0.08], [0.02], [0.5]]) == [2, 4]


def test_static_loop_stiffness_is_kp_times_the_apparent_mass():
    s = load_scenario("fig2")
    x, rz = ident.static_loop_stiffness(s, 3), ident.static_loop_stiffness(s, 2)
    fast = with_overrides(s, **{"robot.position_loop_frequency": 60.0})
    assert ident.static_loop_stiffness(fast, 3) == pytest.approx(4 * x, rel=1e-9)
    # a hand of a few kN/m (N·m/rad: tens) is not negligible against the loop's own stiffness
    assert 1e3 < x < 1e6 and 10 < rz < 1e3


def _synthetic_curves(T=0.025, Kp=None, nan_at=None):
    """Searched curves as :func:`identify` makes them, m_crit from the law with the loop's
    own stiffness ``Kp`` (per kind) in series, the hand damping check at half its help."""
    Kp = Kp or {"translational": 1e4, "rotational": 60.0}
    grids = {"translational": [500.0, 2000.0, 5000.0], "rotational": [5.0, 20.0, 80.0]}
    kinds, curves = {}, []
    for kind, Ks in grids.items():
        name = "x" if kind == "translational" else "rz"
        kinds[name] = {"dof": name, "stiffness": Ks,
                       "damping_ratios": [10.0, 5.0], "static_loop_stiffness": 1.3 * Kp[kind],
                       "check_hand_damping": 1.0}  # fmt: skip
        for K in Ks:
            for R, D in ((10.0, 0.0), (5.0, 0.0), (10.0, 1.0)):
                m = (T * K * Kp[kind] / (K + Kp[kind]) - 0.5 * D) / R
                if nan_at == (kind, K, R, D):
                    m = math.nan
                curves.append({"kind": name, "stiffness": K, "damping_ratio": R,
                               "hand_damping": D, "m_crit": m, "runs": [{}] * 4,
                               "samples": [(0.98 * m, 0.1), (1.02 * m, -0.1)]})  # fmt: skip
    return kinds, curves


def test_summary_and_table_of_known_curves():
    from drake_admittance.commands.identify import format_table

    kinds, curves = _synthetic_curves()
    r = ident.summarize(load_scenario("fig2"), kinds, curves, wall=1.0, quick=False, workers=2)
    for name, Kp in (("x", 1e4), ("rz", 60.0)):
        k = r["dofs"][name]
        assert k["series"]["lag"] == pytest.approx(0.025, rel=0.01)
        assert k["series"]["loop_stiffness"] == pytest.approx(Kp, rel=0.03)
        assert k["lag_ratio_difference"] == pytest.approx(0.0, abs=1e-12)  # m ∝ 1/R_d
        # the plain rule's T lies between the lags the stiffest and the softest point need
        need = [row["lag_at_point"][0] for row in k["rows"]]
        assert min(need) < k["lag"] < max(need) and k["max_relative"] > 0.05
        # half of D_h helps, as built
        assert [c["damping_share"] for c in k["hand_damping_check"]] == pytest.approx([0.5] * 3)
        lim = r["stability_limit"][name]
        assert lim["lag"] == k["series"]["lag"] and lim["damping_share"] == pytest.approx([0.5] * 3)
        assert lim["stiffness"] == [c["stiffness"] for c in k["hand_damping_check"]]
    assert sorted(r["stability_limit"]) == ["rz", "x"]
    assert r["runs"] == 4 * len(curves)
    text = format_table(r)
    assert "robot.stability_limit: {" in text and "K_p" in text
    json.dumps(ident.jsonable(r), allow_nan=False)  # strict JSON


def test_summary_survives_an_unmeasured_point():
    from drake_admittance.commands.identify import format_table

    kinds, curves = _synthetic_curves(nan_at=("rotational", 20.0, 5.0, 0.0))
    r = ident.summarize(load_scenario("fig2"), kinds, curves, wall=1.0, quick=False, workers=2)
    row = r["dofs"]["rz"]["rows"][1]
    assert math.isnan(row["m_crit"][1]) and math.isfinite(row["m_crit"][0])
    assert "—" in format_table(json.loads(json.dumps(ident.jsonable(r))))


# --- the scenario it writes ---------------------------------------------------------------


LIMITS = {"x": {"lag": 0.0234, "loop_stiffness": 8000.0, "stiffness": [500.0, 2000.0],
                 "damping_share": [0.1, 0.5]},
          "rz": {"lag": 0.0123, "loop_stiffness": 40.0, "stiffness": [20.0],
                 "damping_share": [-0.05]}}  # fmt: skip


def _limits_of(s):
    return {n: dataclasses.asdict(getattr(s.robot.stability_limit, n)) for n in LIMITS}


@pytest.mark.parametrize(
    "text",
    [
        "name: a\nduration: 2.0\n",
        "name: b\nrobot:\n  position_loop_frequency: 20  # Hz\nsensor:\n  delay_ticks: 2\n",
        "# head\nrobot:\n    stability_limit: {x: {lag: 0.1}}\n    command_delay_ticks: 3\n",
        "robot:\n  stability_limit:\n    x:\n      lag: 0.1\n  command_delay_ticks: 3\n",
    ],
)
def test_written_scenario_loads_with_the_limit_and_keeps_the_rest(tmp_path, text):
    src = tmp_path / "src.yaml"
    src.write_text(text)
    out = tmp_path / "out.yaml"
    ident.write_scenario(src, LIMITS, out)
    before, after = load_scenario(src), load_scenario(out)
    for n, d in _limits_of(after).items():
        for k, v in d.items():
            assert v == pytest.approx(LIMITS[n][k], rel=1e-3), (n, k)
    back = ident._limit_overrides(_limits_of(before))
    assert with_overrides(after, **back) == before  # nothing else changed
    assert after.robot.stability_limit.y == before.robot.stability_limit.y  # not measured
    for line in text.splitlines():  # a text edit: comments and other fields stay
        if "stability_limit" not in line and "x:" not in line and "lag: 0.1" not in line:
            assert line in out.read_text()


def test_flow_style_robot_falls_back_to_a_full_dump(tmp_path):
    src = tmp_path / "src.yaml"
    src.write_text("robot: {command_delay_ticks: 2}\n")
    out = tmp_path / "out.yaml"
    ident.write_scenario(src, LIMITS, out)
    s = load_scenario(out)
    assert s.robot.stability_limit.x.lag == pytest.approx(0.0234)
    assert s.robot.command_delay_ticks == 2


# --- the field and the command's bad input ------------------------------------------------


@pytest.mark.parametrize(
    "key, bad",
    [("lag", 0.0), ("lag", -1.0), ("loop_stiffness", math.inf), ("stiffness", [2000.0, 500.0]),
     ("damping_share", [0.1]), ("damping_share", [0.1, 0.5, 1.5])],
)  # fmt: skip
def test_stability_limit_is_validated(key, bad):
    with pytest.raises(ValueError, match=rf"robot\.stability_limit\.z\.{key}"):
        with_overrides(load_scenario("fig2"), **{f"robot.stability_limit.z.{key}": bad})


def test_default_limit_is_the_lwr_loop_per_dof():
    lim = RobotParams().stability_limit
    for n in ("rx", "ry", "rz", "x", "y", "z"):
        d = getattr(lim, n)
        assert 0.005 < d.lag < 0.1 and d.loop_stiffness > 0 and len(d.stiffness) == 3
    # along z the arm's pose makes the loop far stiffer at E than along x
    assert lim.z.loop_stiffness > 5 * lim.x.loop_stiffness


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--ratio-factor", "1"], ["--ratio-factor"]),
        (["--ratio-factor", "-0.5"], ["--ratio-factor"]),
        (["--workers", "0"], ["--workers"]),
        (["--scenario", "no_such_scenario"], ["no_such_scenario"]),
    ],
)
def test_bad_arguments_exit_2_naming_them(argv, words, capsys):
    assert cli.main(["identify", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and all(w in err for w in words)


def test_bad_scenario_field_exits_2_naming_it(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot:\n  stability_limit: {x: {lag: -0.01}}\n")
    assert cli.main(["identify", "--scenario", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "robot.stability_limit.x.lag" in err and len(err.strip().splitlines()) == 1


# --- closed loop --------------------------------------------------------------------------

SLOW_LOOP = """\
# A slower, more delayed position loop than the LWR 4+'s (the shape of a frozen benchmark's,
# built here): 20 Hz inverse dynamics, 8 Hz reference bandwidth, 3 + 2 ticks of delay.
name: slow_loop
robot:
  position_loop_frequency: 20
  reference_bandwidth: 8
  command_delay_ticks: 3
sensor:
  delay_ticks: 2
controller:
  active_dofs: [false, false, true, true, false, false]  # rz and x: one DOF of each kind
"""


def _identify_quick(tmp_path, text, name, capsys, out=None):
    src = tmp_path / f"{name}.yaml"
    src.write_text(text)
    argv = ["identify", "--scenario", str(src), "--quick", "--json"]
    argv += ["--out", str(out)] if out is not None else []
    assert cli.main(argv) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.slow
def test_a_slower_more_delayed_loop_gets_a_larger_lag(tmp_path, capsys):
    out = tmp_path / "identified.yaml"
    slow = _identify_quick(tmp_path, SLOW_LOOP, "slow_loop", capsys, out)
    default = _identify_quick(
        tmp_path,
        "name: lwr\ncontroller:\n  active_dofs: [false, false, true, true, false, false]\n",
        "lwr",
        capsys,
    )
    # the loop's parts add 50 % of lag (2ζ/ω: 27.9 vs 18.6 ms and 11.1 vs 7.4 ms, 5 vs 2
    # ticks of delay); the law with the loop's own stiffness in series sees it on both kinds
    # (measured 37.1 vs 25.1 ms along x, 37.5 vs 25.2 ms about z)
    for name in ("x", "rz"):  # the active DOFs are measured
        s, d = slow["dofs"][name], default["dofs"][name]
        assert s["series"]["lag"] > 1.3 * d["series"]["lag"], name
        assert s["series"]["max_relative"] < 0.05 and d["series"]["max_relative"] < 0.05
        # the 20 Hz loop is also (20/30)² as stiff: K_p 4.3 vs 10.0 kN/m, 26 vs 61 N·m/rad
        assert s["series"]["loop_stiffness"] < 0.6 * d["series"]["loop_stiffness"], name
        assert all(m is not None and m > 0 for row in s["rows"] for m in row["m_crit"])
    written = load_scenario(out).robot.stability_limit
    assert written.x.lag == pytest.approx(slow["stability_limit"]["x"]["lag"], rel=1e-3)
    assert written.x.damping_share == [0.0]  # quick: no hand-damping check, the safe side
    assert load_scenario(out).robot.position_loop_frequency == 20
