"""A user's own scenarios, written in the YAML schema without a ``strategy`` line (issue 14):
calibration run → ``tune`` → ε into ``controller.threshold`` → ``simulate`` runs the default
strategy, ``robust``, on exactly that ε, passively."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import scenario_run

from drake_admittance.cli import main
from drake_admittance.logs import save_npz
from drake_admittance.scenario import ControllerParams, load_scenario, shipped_scenarios

# The user's own stiffening (no shipped scenario has it): the relaxed arm of the shipped
# `calibration` run, whose log the user tunes on, stiffening once to 2200 N/m; THRESHOLD is
# where the user pastes tune's ε. Units: s, m, N/m, N·s/m, Hz, rad.
STIFFENING = """\
name: my_stiffening
duration: 4.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 0]
  stiff_stiffness: [0, 0, 0, 2200, 0, 0]
  relaxed_damping: [0, 0, 0, 15, 0, 0]
  stiff_damping: [0, 0, 0, 45, 0, 0]
  episodes:
    - {start: 1.5, ramp_up: 0.2, hold: 1.5, ramp_down: 0.3}
  motion:
    amplitudes:
      - [0, 0, 0, 0.07, 0, 0]
      - [0, 0, 0, 0.03, 0, 0]
    frequencies: [0.2, 0.45]
    phases: [0.3, 1.7]
    ramp_in: 0.5
controller:
  threshold: THRESHOLD
"""


def test_the_schema_defaults_to_robust_on_the_calibration_runs_epsilon(tmp_path):
    """A scenario without a ``strategy`` line runs ``robust``; the default ε is robust's."""
    c = ControllerParams()
    assert c.strategy == "robust"
    shipped = load_scenario("fig2_robust").controller  # robust's ε tuned on `calibration`
    assert c.threshold == shipped.threshold == shipped.strategy_thresholds["robust"]
    path = tmp_path / "bare.yaml"
    path.write_text("name: bare\n")
    assert load_scenario(path).controller.strategy == "robust"


@pytest.mark.parametrize("name", sorted(shipped_scenarios()))
def test_every_shipped_scenario_runs_its_strategy_on_that_strategys_epsilon(name):
    """A shipped scenario that adapts states its strategy (none relies on the schema's
    default), and its ``controller.threshold`` is that strategy's tuned ε (from its
    ``strategy_thresholds``; fig2's where it carries none); a calibration or
    relaxed run holds M, D (its ψ is the same whatever the strategy)."""
    from pydrake.common.yaml import yaml_load

    raw = yaml_load(filename=str(shipped_scenarios()[name])).get("controller", {})
    c = load_scenario(name).controller
    if not c.adaptation:
        assert not load_scenario(name).human.episodes  # relaxed guiding only
        return
    assert "strategy" in raw, f"{name}.yaml adapts: it must say which strategy"
    eps = c.strategy_thresholds.get(c.strategy)  # sensor-faults carries fig2's ε only
    assert c.threshold == (eps if eps is not None else load_scenario("fig2").controller.threshold)


@pytest.mark.slow
def test_calibrate_tune_paste_simulate(tmp_path, capsys):
    # the calibration run's log, as `simulate --scenario calibration` writes it (the 62 s
    # run is shared with test_calibration: simulated once per session)
    (tmp_path / "cal").mkdir()
    log = str(tmp_path / "cal" / "run.npz")
    save_npz(log, scenario_run("calibration").arrays)
    capsys.readouterr()

    # the report says whose ε it is and where it goes
    assert main(["tune", log]) == 0
    out, err = capsys.readouterr()
    report = out
    assert "warning" not in err  # M, D held: nothing adapted during the calibration run
    assert "for strategy       robust (the default): write epsilon into controller.threshold" in (
        report
    )
    assert main(["tune", log, "--json"]) == 0
    tuned = json.loads(capsys.readouterr().out)
    assert tuned["valid"] and tuned["model"] == "tail" and tuned["strategy"] == "robust"
    eps = float(tuned["epsilon"])
    assert f"epsilon = {eps:.6g}" in report
    # the tail model's ε sits in the upper tail of the run's own ψ (after the fade-in)
    with np.load(log) as a:
        psi = a["psi"][a["t"] >= float(a["tuning_start"]) - 1e-12]
        assert np.all(a["inertia"][:, 3] == a["inertia"][0, 3])  # M held at m(0)
    assert np.quantile(psi, 0.999) < eps < 1.1 * psi.max()

    stiff = tmp_path / "my_stiffening.yaml"
    stiff.write_text(STIFFENING.replace("THRESHOLD", repr(eps)))
    out = tmp_path / "stiff"
    assert main(["simulate", "--scenario", str(stiff), "--out", str(out)]) == 0
    assert f"my_stiffening (robust, epsilon {eps:g})" in capsys.readouterr().out
    m = json.loads((out / "metrics.json").read_text())
    assert m["strategy"] == "robust" and m["adaptation"] is True
    assert m["threshold"] == eps
    with np.load(out / "run.npz") as a:
        assert float(a["threshold"]) == eps
        assert a["inertia"][:, 3].max() > a["inertia"][0, 3]  # it adapted: the arm oscillated
    assert m["completed"] and m["passivity_violations"] == 0 and m["deficit"] == 0.0
    assert m["tank_min"] >= 0.1  # δ
    assert m["peak_inertia"] <= 15.0  # robust's cap, not the paper's lock-up
