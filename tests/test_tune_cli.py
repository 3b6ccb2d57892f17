"""``drake-admittance tune``: npz/CSV logs, report, JSON, plot and exit codes 0/1/2."""

from __future__ import annotations

import json

import numpy as np
import pytest

from drake_admittance.cli import main
from drake_admittance.tuning import tune_threshold

DT = 0.01  # s: 100 Hz keeps the files small
N = 12_000  # 120 s: the tail model needs ≥ 100 samples above the 0.99 quantile


def make_log(seed: int = 0, n: int = N) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    t = np.arange(n) * DT
    psi = rng.lognormal(-2.0, 0.5, size=n)
    return t, psi


def write_npz(path, t, psi, **extra):
    np.savez(path, t=t, psi=psi, **extra)
    return str(path)


def write_csv(path, t, psi, header="t,psi"):
    np.savetxt(
        path, np.column_stack([t, psi]), fmt="%.17g", delimiter=",", header=header, comments=""
    )
    return str(path)


def one_line_error(capsys) -> str:
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("drake-admittance tune: error:")
    return lines[0]


# -----------------------------------------------------------------------------------------
# valid and invalid logs
# -----------------------------------------------------------------------------------------


def test_npz_valid_report_exit_0(tmp_path, capsys):
    t, psi = make_log()
    log = write_npz(tmp_path / "run.npz", t, psi)
    assert main(["tune", log]) == 0
    out = capsys.readouterr().out
    r = tune_threshold(psi, DT)
    for text in ("epsilon", "mu", "sigma", "MC", "Q1", "Q3", "fences", "outliers"):
        assert text in out
    assert f"{r.epsilon:.6g}" in out
    assert "valid for tuning   yes" in out


def test_json_output_matches_library(tmp_path, capsys):
    t, psi = make_log(1)
    log = write_npz(tmp_path / "run.npz", t, psi)
    assert main(["tune", log, "--json", "--confidence", "0.999"]) == 0
    d = json.loads(capsys.readouterr().out)
    r = tune_threshold(psi, float(np.median(np.diff(t))), confidence=0.999)
    assert d["epsilon"] == r.epsilon and d["mu"] == r.mu and d["sigma"] == r.sigma
    assert d["valid"] is True and d["reasons"] == []
    assert d["confidence"] == 0.999
    assert d["sample_period"] == pytest.approx(DT)
    for key in ("medcouple", "q1", "q3", "lower_fence", "upper_fence", "outlier_fraction"):
        assert key in d


def test_csv_and_npz_agree(tmp_path, capsys):
    t, psi = make_log(2)
    npz = write_npz(tmp_path / "run.npz", t, psi)
    csv = write_csv(tmp_path / "run.csv", t, psi)
    assert main(["tune", npz, "--json"]) == 0
    a = json.loads(capsys.readouterr().out)
    assert main(["tune", csv, "--json"]) == 0
    b = json.loads(capsys.readouterr().out)
    assert a == b


def test_csv_extra_columns_and_sample_period_option(tmp_path, capsys):
    t, psi = make_log(3)
    path = tmp_path / "log.csv"
    data = np.column_stack([t, np.full_like(t, 7.0), psi])
    np.savetxt(path, data, fmt="%.17g", delimiter=",", header="t, other, psi", comments="")
    assert main(["tune", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["sample_period"] == pytest.approx(DT)
    # --sample-period overrides t (here it makes the log 7 s long: bad input)
    assert main(["tune", str(path), "--sample-period", "0.001"]) == 2
    assert "too short" in one_line_error(capsys)


def test_psi_only_npz_needs_sample_period(tmp_path, capsys):
    _, psi = make_log(4)
    path = tmp_path / "psi.npz"
    np.savez(path, psi=psi)
    assert main(["tune", str(path)]) == 2
    assert "--sample-period" in one_line_error(capsys)
    assert main(["tune", str(path), "--sample-period", str(DT), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["n_samples"] == N


def test_simulate_log_tuning_start_drops_the_fade_in(tmp_path, capsys):
    """run.npz from ``simulate`` holds ``tuning_start``; ψ is 0 before it."""
    t, psi = make_log(7, n=N + 200)
    psi[:200] = 0.0  # the first 2 s
    log = write_npz(tmp_path / "run.npz", t, psi, tuning_start=np.array(2.0))
    assert main(["tune", log, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["n_samples"] == N and d["n_dropped"] == 200
    assert d["t_first"] == pytest.approx(2.0)
    assert d["epsilon"] == tune_threshold(psi[200:], DT).epsilon
    assert main(["tune", log]) == 0
    assert "200 samples before tuning_start dropped" in capsys.readouterr().out
    # without tuning_start the zeros are bad input
    log2 = write_npz(tmp_path / "raw.npz", t, psi)
    assert main(["tune", log2]) == 2
    assert "> 0" in one_line_error(capsys)


def test_invalid_log_exit_1_report_still_printed(tmp_path, capsys):
    t, psi = make_log(5)
    psi[2000:2030] = 1e3 * np.median(psi)  # 30 samples = 300 ms from t = 20 s
    log = write_npz(tmp_path / "run.npz", t, psi)
    assert main(["tune", log]) == 1
    out = capsys.readouterr().out
    assert "valid for tuning   NO" in out
    assert "t = 20.000 s" in out and "0.300 s" in out
    assert main(["tune", log, "--json"]) == 1
    d = json.loads(capsys.readouterr().out)
    assert d["valid"] is False and len(d["reasons"]) == 1
    assert d["longest_outlier_run_start"] == pytest.approx(20.0)
    # a looser rule makes the same log valid
    assert main(["tune", log, "--max-outlier-run", "0.5"]) == 0


@pytest.mark.slow
def test_plot_writes_png(tmp_path, capsys):
    t, psi = make_log(6)
    log = write_npz(tmp_path / "run.npz", t, psi)
    png = tmp_path / "hist.png"
    assert main(["tune", log, "--plot", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10_000
    assert str(png) in capsys.readouterr().out


# -----------------------------------------------------------------------------------------
# bad input: exit 2, one line, no traceback
# -----------------------------------------------------------------------------------------


def test_missing_file(tmp_path, capsys):
    assert main(["tune", str(tmp_path / "nope.npz")]) == 2
    assert "no such file" in one_line_error(capsys)


def test_npz_without_psi(tmp_path, capsys):
    t, psi = make_log()
    path = tmp_path / "run.npz"
    np.savez(path, t=t, index=psi)
    assert main(["tune", str(path)]) == 2
    line = one_line_error(capsys)
    assert "'psi'" in line and "index" in line


def test_corrupt_npz(tmp_path, capsys):
    path = tmp_path / "run.npz"
    path.write_bytes(b"this is not a zip file at all")
    assert main(["tune", str(path)]) == 2
    assert "npz" in one_line_error(capsys)


def test_npz_length_mismatch(tmp_path, capsys):
    t, psi = make_log()
    log = write_npz(tmp_path / "run.npz", t[:-5], psi)
    assert main(["tune", log]) == 2
    assert "shape" in one_line_error(capsys)


def test_csv_wrong_columns(tmp_path, capsys):
    t, psi = make_log()
    log = write_csv(tmp_path / "run.csv", t, psi, header="time,index")
    assert main(["tune", log]) == 2
    assert "t,psi" in one_line_error(capsys)


def test_malformed_csv(tmp_path, capsys):
    t, psi = make_log()
    path = tmp_path / "run.csv"
    write_csv(path, t, psi)
    lines = path.read_text().splitlines()
    lines[100] = "1.0,oops"
    path.write_text("\n".join(lines) + "\n")
    assert main(["tune", str(path)]) == 2
    assert "malformed CSV" in one_line_error(capsys)


@pytest.mark.parametrize(
    "mutate, match",
    [
        (lambda p: p.__setitem__(10, 0.0), "> 0"),
        (lambda p: p.__setitem__(10, -2.0), "> 0"),
        (lambda p: p.__setitem__(10, np.nan), "non-finite"),
        (lambda p: p.__setitem__(10, np.inf), "non-finite"),
    ],
)
@pytest.mark.parametrize("fmt", ["npz", "csv"])
def test_bad_psi_values(tmp_path, capsys, mutate, match, fmt):
    t, psi = make_log()
    mutate(psi)
    if fmt == "npz":
        log = write_npz(tmp_path / "run.npz", t, psi)
    else:
        log = write_csv(tmp_path / "run.csv", t, psi)
    assert main(["tune", log]) == 2
    assert match in one_line_error(capsys)


def test_under_60_s(tmp_path, capsys):
    t, psi = make_log(n=5_999)  # 59.99 s
    log = write_npz(tmp_path / "run.npz", t, psi)
    assert main(["tune", log]) == 2
    assert "too short" in one_line_error(capsys)


def test_bad_options(tmp_path, capsys):
    t, psi = make_log()
    log = write_npz(tmp_path / "run.npz", t, psi)
    assert main(["tune", log, "--confidence", "1.5"]) == 2
    assert "confidence" in one_line_error(capsys)
    assert main(["tune", log, "--sample-period", "-1"]) == 2
    assert "sample_period" in one_line_error(capsys)


def test_non_increasing_time(tmp_path, capsys):
    t, psi = make_log()
    log = write_npz(tmp_path / "run.npz", np.zeros_like(t), psi)
    assert main(["tune", log]) == 2
    assert "sample period" in one_line_error(capsys)


# -----------------------------------------------------------------------------------------
# issue 12: --model, --false-alarms-per-minute, --start/--end
# -----------------------------------------------------------------------------------------


def test_model_option_selects_the_threshold(tmp_path, capsys):
    t, psi = make_log(8)
    log = write_npz(tmp_path / "run.npz", t, psi)
    for model in ("tail", "lognormal"):
        assert main(["tune", log, "--json", "--model", model]) == 0
        d = json.loads(capsys.readouterr().out)
        assert d["model"] == model
        assert d["epsilon"] == tune_threshold(psi, DT, model=model).epsilon
        assert {f["model"] for f in d["fits"]} == {"tail", "lognormal"}
    assert main(["tune", log]) == 0  # default: the tail model
    out = capsys.readouterr().out
    assert "model tail" in out and "tail fit" in out and "GPD" in out


def test_false_alarms_per_minute_uses_the_log_period(tmp_path, capsys):
    t, psi = make_log(9)  # 100 Hz: 6 per minute is 1e-3 of the samples
    log = write_npz(tmp_path / "run.npz", t, psi)
    assert main(["tune", log, "--json", "--false-alarms-per-minute", "6"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["confidence"] == pytest.approx(0.999, rel=1e-12)
    assert d["false_alarms_per_minute"] == pytest.approx(6.0)
    assert d["epsilon"] == pytest.approx(tune_threshold(psi, DT, confidence=0.999).epsilon)


def test_window_tunes_on_a_stretch(tmp_path, capsys):
    t, psi = make_log(10, n=30_000)  # 300 s at 100 Hz
    psi[:10_000] *= 5.0  # a livelier first 100 s
    log = write_npz(tmp_path / "run.npz", t, psi)
    assert main(["tune", log, "--json", "--start", "120", "--end", "240"]) == 0
    d = json.loads(capsys.readouterr().out)
    keep = (t >= 120) & (t < 240)
    assert d["n_samples"] == 12_000 and d["n_outside_window"] == 18_000
    assert d["t_first"] == pytest.approx(120.0)
    assert d["epsilon"] == tune_threshold(psi[keep], DT).epsilon
    # the open-ended windows
    assert main(["tune", log, "--json", "--start", "150"]) == 0
    assert json.loads(capsys.readouterr().out)["n_samples"] == 15_000
    assert main(["tune", log, "--json", "--end", "120"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["n_samples"] == 12_000
    assert d["epsilon"] > 3 * tune_threshold(psi[keep], DT).epsilon  # the lively stretch
    # a window on top of tuning_start
    log2 = write_npz(tmp_path / "run2.npz", t, psi, tuning_start=np.array(200.0))
    assert main(["tune", log2, "--json", "--start", "100"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["n_samples"] == 10_000 and d["n_dropped"] == 20_000


@pytest.mark.parametrize(
    "extra, match",
    [
        (["--model", "gaussian"], "--model"),
        (["--confidence", "0"], "--confidence"),
        (["--confidence", "1"], "--confidence"),
        (["--confidence", "-0.5"], "--confidence"),
        (["--confidence", "nan"], "--confidence"),
        (["--false-alarms-per-minute", "0"], "--false-alarms-per-minute must be > 0"),
        (["--false-alarms-per-minute", "-6"], "--false-alarms-per-minute must be > 0"),
        (["--false-alarms-per-minute", "7000"], "--false-alarms-per-minute must be < 6000"),
        (["--start", "500"], "--start/--end"),
        (["--end", "0"], "--start/--end"),
        (["--start", "50", "--end", "40"], "--end"),
        (["--start", "20", "--end", "60"], "too short"),
        (["--start", "nan"], "--start"),
    ],
)
def test_bad_options_exit_2_and_write_nothing(tmp_path, capsys, extra, match):
    t, psi = make_log(11)
    log = write_npz(tmp_path / "run.npz", t, psi)
    png = tmp_path / "out.png"
    assert main(["tune", log, "--plot", str(png), *extra]) == 2
    out, err = capsys.readouterr()
    assert out == "" and "Traceback" not in err
    (line,) = err.strip().splitlines()
    assert match in line, line
    assert not png.exists()


def test_confidence_and_rate_are_exclusive(tmp_path, capsys):
    t, psi = make_log(11)
    log = write_npz(tmp_path / "run.npz", t, psi)
    with pytest.raises(SystemExit) as e:
        main(["tune", log, "--confidence", "0.99", "--false-alarms-per-minute", "6"])
    assert e.value.code == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "--false-alarms-per-minute" in line and "not allowed with" in line


def test_too_few_samples_above_the_tail_threshold(tmp_path, capsys):
    t, psi = make_log(12, n=7_000)  # 70 s at 100 Hz: 70 samples above the 0.99 quantile
    log = write_npz(tmp_path / "run.npz", t, psi)
    png = tmp_path / "out.png"
    assert main(["tune", log, "--plot", str(png)]) == 2
    line = one_line_error(capsys)
    assert "--model tail" in line and "at least 100 samples" in line and "70" in line
    assert not png.exists()
    assert main(["tune", log, "--model", "lognormal"]) == 0  # eq. 11 needs no tail


# -----------------------------------------------------------------------------------------
# whose ε it is, and a log whose M, D moved
# -----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("argv", "strategy", "line"),
    [
        ([], "robust", "for strategy       robust (the default): write epsilon into"),
        (["--model", "lognormal"], "paper", "threshold, with controller.strategy: paper"),
    ],
)
def test_report_names_the_strategy_whose_threshold_it_is(tmp_path, capsys, argv, strategy, line):
    t, psi = make_log(5)
    log = write_npz(tmp_path / "run.npz", t, psi)
    assert main(["tune", log, *argv]) == 0
    out = capsys.readouterr().out.splitlines()
    k = next(i for i, s in enumerate(out) if s.startswith("threshold          epsilon ="))
    assert line in out[k + 1]  # right under the ε
    assert main(["tune", log, "--json", *argv]) == 0
    assert json.loads(capsys.readouterr().out)["strategy"] == strategy


def test_a_log_whose_inertia_moved_is_tuned_with_a_warning(tmp_path, capsys):
    t, psi = make_log(6)
    inertia = np.full((t.size, 6), 0.5)
    damping = np.full((t.size, 6), 5.0)
    held = write_npz(tmp_path / "held.npz", t, psi, inertia=inertia, damping=damping)
    assert main(["tune", held, "--json"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["n_adapted"] == 0 and err == ""
    damping[7000:7040, 3] = 9.0  # 40 samples with a raised damping
    moved = write_npz(tmp_path / "moved.npz", t, psi, inertia=inertia, damping=damping)
    assert main(["tune", moved, "--json", "--start", "10"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["n_adapted"] == 40
    assert "warning" in err and "40 of the samples" in err and "adaptation: false" in err
    # outside the window: silent (60 s hold too few samples above u for the tail model)
    assert main(["tune", moved, "--json", "--end", "60", "--model", "lognormal"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["n_adapted"] == 0 and err == ""


def _guiding(t, seed=7, ringing=0.0, f=4.0):
    """An EE velocity along x [m/s] (N×6): slow guiding (0.3 Hz, 0.1 m/s) plus a ``ringing``
    [m/s] amplitude at ``f`` Hz from t = 100 s on."""
    v = np.zeros((t.size, 6))
    v[:, 3] = 0.1 * np.sin(2 * np.pi * 0.3 * t)
    v[:, 3] += ringing * np.sin(2 * np.pi * f * t) * (t >= 100.0)
    return v


def test_a_calibration_run_that_oscillated_or_stopped_is_not_valid(tmp_path, capsys):
    """ψ of a loop that oscillated or was braked is no sample of relaxed guiding: exit 1 with
    the reason. The envelope of a 4 Hz ringing of amplitude A: the zero-phase 3 Hz high-pass
    passes 1/(1 + (3/4)^8) = 0.91 of it, and a 50 ms mean of its square at 100 Hz (5 samples,
    a fifth of a period) lies between its RMS and its peak: 0.91 A/√2 .. 0.91 A."""
    t, psi = make_log(8)
    act = np.array([0, 0, 0, 1, 0, 0], dtype=bool)
    calm = write_npz(tmp_path / "calm.npz", t, psi, ee_velocity=_guiding(t), active_dofs=act)
    assert main(["tune", calm, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["valid"] and d["protective_stop_t"] is None and d["envelope_max_mm_s"] < 1.0
    shaky = _guiding(t, ringing=0.03)  # 30 mm/s at 4 Hz from 100 s
    bad = write_npz(tmp_path / "osc.npz", t, psi, ee_velocity=shaky, active_dofs=act)
    assert main(["tune", bad, "--json"]) == 1
    d = json.loads(capsys.readouterr().out)
    assert not d["valid"] and "oscillated" in d["reasons"][0]
    gain = 1.0 / (1.0 + (3.0 / 4.0) ** 8)
    assert 30.0 * gain / np.sqrt(2) < d["envelope_max_mm_s"] < 30.0 * gain * 1.02
    assert d["envelope_max_t"] >= 99.9
    # the same log, tuned on its first 100 s only, is calm again
    assert main(["tune", bad, "--json", "--end", "100", "--model", "lognormal"]) == 0
    capsys.readouterr()
    stop = np.zeros(t.size)
    stop[3000:] = 1.0  # braked from t = 30 s
    braked = write_npz(tmp_path / "stop.npz", t, psi, protective_stop=stop)
    assert main(["tune", braked]) == 1
    out = capsys.readouterr().out
    assert "valid for tuning   NO" in out and "protective stop tripped at t = 30 s" in out
    assert "not valid for tuning" in out and "nominal_inertia" in out
