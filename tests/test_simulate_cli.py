"""``drake-admittance simulate`` end to end on short runs."""

import json

import numpy as np
import pytest

from drake_admittance.cli import main

SPEC6 = [
    "t",
    "ee_velocity",
    "reference_velocity",
    "wrench",
    "psi",
    "detected",
    "inertia",
    "damping",
    "tank_energy",
    "deficit",
    "kinetic_energy",
    "port_work",
    "human_stiffness",
    "q",
    "tau",
    "human_force",
]


@pytest.mark.slow
@pytest.mark.parametrize("extra", [[], ["--no-adaptation"]])
def test_simulate_writes_log_metrics_and_figure(tmp_path, extra):
    out = tmp_path / "run"
    rc = main(["simulate", "--duration", "0.6", "--out", str(out), "--quiet", *extra])
    assert rc == 0
    log = np.load(out / "run.npz")
    n = log["t"].size
    assert n == 601
    for key in SPEC6:
        assert key in log, key
        assert log[key].shape[0] == n, key
    assert log["q"].shape == (n, 7) and log["tau"].shape == (n, 7)
    assert log["ee_velocity"].shape == (n, 6)
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["completed"] is True
    assert metrics["adaptation"] is (not extra)
    assert (out / "fig2.png").stat().st_size > 10_000


@pytest.mark.slow
def test_simulate_prints_summary(tmp_path, capsys):
    rc = main(["simulate", "--duration", "0.3", "--out", str(tmp_path), "--quiet"])
    assert rc == 0
    rc = main(["simulate", "--duration", "0.3", "--out", str(tmp_path)])
    assert rc == 0
    out = capsys.readouterr().out
    assert "real-time factor" in out and "passivity margin" in out
    assert "plant: physically plausible, max |q̇|/limit" in out


@pytest.mark.slow
def test_fixed_admittance_at_the_torque_limits_still_writes_its_log(tmp_path):
    """A very stiff, undamped hand destabilises the fixed admittance until the joint torques
    saturate at the URDF effort limits; the run still writes a complete, finite log. (An
    unbounded hand, ``max_force: .inf``: one at the default 150 N cannot saturate them.)"""
    yaml = tmp_path / "wild.yaml"
    yaml.write_text(
        "name: wild\nduration: 1.5\n"
        "human: {relaxed_stiffness: [0,0,0,8000,0,0], stiff_stiffness: [0,0,0,8000,0,0],"
        " relaxed_damping: [0,0,0,0,0,0], stiff_damping: [0,0,0,0,0,0], max_force: .inf}\n"
        "controller: {strategy: paper, threshold: 1.78, adaptation: false}\n"
    )
    out = tmp_path / "wild"
    assert main(["simulate", "--scenario", str(yaml), "--out", str(out), "--quiet"]) == 0
    log = np.load(out / "run.npz")
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["ticks"] == log["t"].size
    assert metrics["max_abs_tau_ratio"] == pytest.approx(1.0)  # clamped at the limits
    for key in SPEC6:
        assert np.isfinite(log[key]).all(), key


def test_bad_scenario_is_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("duration: -1\n")
    assert main(["simulate", "--scenario", str(bad), "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert "duration" in err and "Traceback" not in err
    assert not (tmp_path / "x").exists()
