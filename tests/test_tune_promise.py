"""``drake_admittance.tuning.promise`` and ``drake-admittance tune-check`` (issue 12): tune on
one stretch, count ψ > ε on the rest, with intervals on clusters of exceedances."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.stats import chi2

from drake_admittance.cli import main
from drake_admittance.tuning import tune_threshold
from drake_admittance.tuning.promise import check_promise, poisson_interval, summarize

DT = 1e-3


def smooth_halfnormal(seconds: float, seed: int, k: int = 30) -> np.ndarray:
    """|moving average of white noise|: marginally |N(0, 1)|, correlated over k ticks."""
    n = round(seconds / DT)
    g = np.random.default_rng(seed).standard_normal(n + k - 1)
    return np.abs(np.convolve(g, np.ones(k) / math.sqrt(k), "valid"))


def test_poisson_interval_is_garwoods():
    assert poisson_interval(0) == (0.0, pytest.approx(-math.log(0.025)))
    lo, hi = poisson_interval(10)
    assert lo == pytest.approx(chi2.ppf(0.025, 20) / 2) and hi == pytest.approx(
        chi2.ppf(0.975, 22) / 2
    )
    assert lo < 10 < hi


def test_counts_are_the_exceedances_of_each_stretch_epsilon():
    psi = smooth_halfnormal(180.0, 1)
    counts = check_promise(psi, DT, 60.0, rates=(6.0,), models=("tail",), progress=False)
    assert len(counts) == 3
    for i, c in enumerate(counts):
        eps = tune_threshold(psi[i * 60_000 : (i + 1) * 60_000], DT, confidence=0.9999).epsilon
        rest = np.delete(psi, np.s_[i * 60_000 : (i + 1) * 60_000])
        assert c.epsilon == eps
        assert c.n_counted == 120_000 and c.n_exceed == np.count_nonzero(rest > eps)
        assert c.requested == pytest.approx(1e-4)


@pytest.mark.slow
def test_stationary_correlated_log_keeps_the_promise():
    """On a stationary, correlated log with a known marginal the tail model's pooled rate is
    close to the request and the lognormal's is far below it (|N| has a light tail)."""
    psi = smooth_halfnormal(300.0, 2)
    s = summarize(check_promise(psi, DT, 60.0, progress=False), DT)
    by = {(x.model, round(x.requested_per_minute)): x for x in s}
    assert 0.5 < by["tail", 60].ratio < 2.0
    assert 1 / 3 < by["tail", 6].ratio < 3.0
    assert by["lognormal", 60].ratio < 0.1
    for x in s:
        assert x.measured_lo <= x.measured <= x.measured_hi
        assert x.n_exceed == 0 or x.n_clusters < x.n_exceed  # clustered


def test_other_log_measures_a_shifted_use():
    base = smooth_halfnormal(120.0, 3)
    gentle = 0.8 * smooth_halfnormal(60.0, 4)
    s = summarize(
        check_promise(base, DT, 60.0, (60.0,), ("tail",), {"gentle": gentle}, progress=False), DT
    )
    (g,) = [x for x in s if x.counted_on == "gentle"]
    assert g.n_counted == 2 * gentle.size
    assert g.ratio < 0.2  # 0.8x the scale: 3.3 sigma -> 4.1 sigma, ~25x rarer


def test_tune_check_cli_writes_tables(tmp_path, capsys):
    t = np.arange(180_000) * DT
    np.savez(tmp_path / "long.npz", t=t, psi=smooth_halfnormal(180.0, 5))
    np.savez(tmp_path / "other.npz", t=t[:60_000], psi=smooth_halfnormal(60.0, 6))
    out = tmp_path / "check"
    argv = ["tune-check", str(tmp_path / "long.npz"), "--other", f"x={tmp_path / 'other.npz'}"]
    assert main([*argv, "--out", str(out)]) == 0
    md = (out / "promise.md").read_text()
    assert md.strip() == capsys.readouterr().out.strip()
    d = json.loads((out / "promise.json").read_text())
    assert {(s["model"], s["counted_on"]) for s in d["summaries"]} == {
        (m, on) for m in ("tail", "lognormal") for on in ("rest", "x")
    }
    assert len(d["counts"]) == 3 * 2 * 2 * 2
    assert "| tail | 1e-04 | 6 |" in md and "Counted on `x`" in md


@pytest.mark.parametrize(
    "extra, match",
    [
        (["--model", "weibull"], "--model"),
        (["--stretch", "0"], "--stretch"),
        (["--stretch", "100"], "--stretch"),
        (["--false-alarms-per-minute", "0"], "--false-alarms-per-minute"),
        (["--false-alarms-per-minute", "60000"], "--false-alarms-per-minute"),
        (["--other", "nonsense"], "--other"),
        (["--stretch", "20"], "--stretch 20: log too short"),
    ],
)
def test_tune_check_bad_input(tmp_path, capsys, extra, match):
    t = np.arange(120_000) * DT
    np.savez(tmp_path / "long.npz", t=t, psi=smooth_halfnormal(120.0, 7))
    out = tmp_path / "check"
    assert main(["tune-check", str(tmp_path / "long.npz"), "--out", str(out), *extra]) == 2
    o, err = capsys.readouterr()
    (line,) = err.strip().splitlines()
    assert match in line and o == ""
    assert not out.exists()
