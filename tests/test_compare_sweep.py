"""``compare`` and ``sweep``: the library functions and CLIs on tiny grids, the sweep through
a real Dask LocalCluster on loopback."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from drake_admittance import compare, sweep
from drake_admittance.cli import main
from drake_admittance.scenario import Episode, load_scenario, with_overrides


def test_point_scenario_sets_stiffness_and_inertia_and_keeps_the_damping_ratio():
    base = sweep.sweep_scenario()
    s = sweep.point_scenario(base, "observer", 2200.0, 1.5)
    assert s.human.stiff_stiffness[3] == 2200.0
    assert s.controller.nominal_inertia[3] == 1.5
    assert s.controller.nominal_damping[3] == pytest.approx(15.0)  # 10 /s · 1.5 kg
    assert s.controller.strategy == "observer"
    assert base.controller.nominal_inertia[3] == 0.5  # the base is not modified
    assert s.human.stiff_stiffness[:3] == [0.0, 0.0, 0.0]


def test_quick_sweep_scenario_fits_its_episode():
    s = sweep.sweep_scenario(quick=True)
    e = s.human.episodes[0]
    assert s.duration == 2.0
    assert e.start + e.ramp_up + e.hold + e.ramp_down <= s.duration


def test_back_to_nominal_measures_from_the_last_detection():
    s = with_overrides(load_scenario("fig2"), duration=4.0)
    s.human.episodes = [Episode(start=1.0, ramp_up=0.1, hold=0.5, ramp_down=0.1)]
    t = np.arange(4000) * 1e-3
    m = np.full((t.size, 6), 0.5)
    d = np.full((t.size, 6), 5.0)
    detected = ((t >= 1.2) & (t <= 1.5)).astype(float)
    m[(t > 1.2) & (t < 2.0), 3] = 2.0  # back within 5 % at t = 2.0
    d[(t > 1.2) & (t < 2.5), 3] = 20.0  # damping back only at t = 2.5
    arrays = {"t": t, "inertia": m, "damping": d, "detected": detected}
    (back,) = compare.back_to_nominal_times(arrays, s)
    assert back == pytest.approx(1.0)
    arrays["detected"] = np.zeros_like(t)
    assert compare.back_to_nominal_times(arrays, s) == [None]


def test_compare_runs_strategies_and_writes_json_and_markdown(tmp_path):
    result = compare.run_compare(["fig2"], ["fixed", "paper"], duration=2.8, progress=False)
    rows = {r["strategy"]: r for r in result["rows"]}
    assert set(rows) == {"fixed", "paper"}
    assert rows["fixed"]["peak_inertia"] == 0.5
    assert rows["paper"]["peak_inertia"] > 0.5  # fig2's first stiff hold starts at 2.3 s
    for r in rows.values():
        assert r["completed"] and r["deficit"] == 0.0
        assert r["hf_rms_stiff_mm_s"] > 0
    assert rows["paper"]["hf_rms_stiff_mm_s"] < rows["fixed"]["hf_rms_stiff_mm_s"]
    js, md = compare.write_outputs(result, tmp_path)
    assert json.loads(js.read_text())["rows"][0]["scenario"] == "fig2"
    text = md.read_text()
    assert "| paper |" in text and "| fixed |" in text
    assert "stab. time [s]" in compare.format_table(result)


def test_compare_cli_rejects_an_unknown_strategy(capsys):
    assert main(["compare", "--strategy", "magic", "--duration", "0.1", "--quiet"]) == 2
    assert "strategy" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv, word",
    [
        (["sweep", "--stiffness", "abc"], "stiffness"),
        (["sweep", "--workers", "0"], "workers"),
        (["sweep", "--inertia", "-1"], "inertia"),
        (["sweep", "--scheduler", "localhost:1"], "scheduler"),
    ],
)
def test_sweep_cli_bad_input_exits_2(argv, word, capsys):
    with pytest.raises(SystemExit) as e:
        code = main(argv)
        raise SystemExit(code)
    assert e.value.code == 2
    assert word in capsys.readouterr().err


def test_sweep_runs_a_tiny_grid_on_a_local_dask_cluster(tmp_path):
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(
        n_workers=1,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    )
    try:
        out = tmp_path / "sweep"
        argv = ["sweep", "--scheduler", cluster.scheduler_address, "--quick", "--quiet"]
        argv += ["--stiffness", "500", "--inertia", "0.5,2", "--strategy", "paper"]
        argv += ["--out", str(out)]
        assert main(argv) == 0
        # the runs went through the cluster's scheduler, not a local pool
        prefixes = cluster.scheduler.task_prefixes
        assert "run_point" in prefixes
        assert prefixes["run_point"].state_counts["memory"] == 2  # both results computed there
    finally:
        cluster.close()
    with (out / "stability.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [(float(r["stiffness"]), float(r["inertia"])) for r in rows] == [
        (500.0, 0.5),
        (500.0, 2.0),
    ]
    for r in rows:
        assert r["completed"] == "True"
        assert float(r["damping"]) == pytest.approx(10.0 * float(r["inertia"]))
        assert float(r["hf_velocity_rms_stiff_mm_s"]) > 0
        assert r["oscillating"] in ("True", "False")
    assert (out / "stability.png").stat().st_size > 1000
    result = json.loads((out / "stability.json").read_text())
    assert result["scheduler"] == cluster.scheduler_address


def test_a_sweep_cell_reports_passivity():
    """Every cell carries its passivity figures, so a chart can show none was violated."""
    row = sweep.run_point(
        {
            "scenario": sweep.sweep_scenario(quick=True),
            "strategy": "paper",
            "stiffness": 2500.0,
            "inertia": 0.5,
            "threshold_mm_s": 50.0,
        }
    )
    assert row["completed"]
    assert row["passivity_violations"] == 0
    assert row["passivity_margin_min"] >= -1e-9
    assert row["deficit"] == 0.0
