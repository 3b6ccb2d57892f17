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


@pytest.mark.slow
def test_compare_runs_strategies_and_writes_json_and_markdown(tmp_path):
    result = compare.run_compare(["fig2"], ["fixed", "paper"], duration=2.8, progress=False)
    rows = {r["strategy"]: r for r in result["rows"]}
    assert set(rows) == {"fixed", "paper"}
    assert rows["fixed"]["peak_inertia"] == 0.5
    assert rows["paper"]["peak_inertia"] > 0.5  # fig2's first stiff hold starts at 2.3 s
    for r in rows.values():
        assert r["completed"] and r["deficit"] == 0.0
        (w,) = r["windows"]  # the 2.8 s run holds fig2's first stiff window (cut short)
        assert w["onset"] is not None and w["residual_mm_s"] > 0
    # the adaptive loop has settled by the end of the (truncated) hold; the fixed one shakes
    # until the protective stop brakes it, so it has no settle time
    paper, fixed = rows["paper"]["windows"][0], rows["fixed"]["windows"][0]
    assert rows["paper"]["protective_stop_time"] is None
    assert not paper["still_oscillating"] and paper["settle_time"] <= 1.0
    assert rows["fixed"]["protective_stop_time"] is not None
    assert fixed["protective_stop"] and fixed["settle_time"] is None
    assert fixed["peak_envelope_mm_s"] > 2 * paper["peak_envelope_mm_s"]
    js, md = compare.write_outputs(result, tmp_path)
    assert json.loads(js.read_text())["rows"][0]["scenario"] == "fig2"
    text = md.read_text()
    assert "| paper |" in text and "| fixed |" in text
    table = compare.format_table(result)
    assert "settle [s]" in table and "protective stop" in table
    assert "stab" not in table.lower()


def _row(**windows_and_run):
    w = {
        "detection_latency": 0.2,
        "peak_envelope_mm_s": 80.0,
        "settle_time": 0.5,
        "residual_mm_s": 2.0,
        "still_oscillating": False,
        "undetected_oscillation": False,
    }
    return {"strategy": "x", "windows": [w, dict(w)], **windows_and_run}


def test_compare_cells_say_never_and_still_oscillating_and_show_the_protective_stop():
    row = _row(protective_stop_time=3.25, relaxed_false_detections=4)
    row["windows"][1].update(
        detection_latency=None,
        undetected_oscillation=True,
        settle_time=None,
        still_oscillating=True,
        residual_mm_s=80.0,
    )
    cells = dict(
        zip(
            [c[1] for c in compare.WINDOW_COLUMNS + compare.COLUMNS],
            compare.table_cells(row),
            strict=True,
        )
    )
    assert cells["latency [s]"] == "0.200 / never"
    assert cells["settle [s]"] == "0.50 / osc."
    assert cells["still osc."] == "no / yes"
    assert cells["residual [mm/s]"] == "2.0 / 80.0"
    assert cells["protective stop"] == "3.250"
    assert cells["relaxed false det."] == "4"
    row["windows"][0]["protective_stop"] = True
    assert compare.table_cells(row)[2] == "stop / osc."
    row["physically_plausible"] = False  # a joint over its limit: said next to the stop
    assert compare.table_cells(row)[-1] == "3.250, NOT plausible"
    row["physically_plausible"] = True
    assert compare.table_cells(row)[-1] == "3.250"
    del row["protective_stop_time"]  # a run without the key: "—"
    assert compare.table_cells(row)[-1] == "—"
    row["physically_plausible"] = False
    assert compare.table_cells(row)[-1] == "NOT plausible"


def test_sweep_classifies_by_residual_still_oscillating_and_early_stop():
    stable = {"completed": True, "still_oscillating": False, "residual_max_mm_s": 2.9}
    assert sweep.classify(stable) == (False, "stable")
    assert sweep.classify({**stable, "residual_max_mm_s": 5.1}) == (True, "residual")
    assert sweep.classify({**stable, "still_oscillating": True}) == (True, "still oscillating")
    assert sweep.classify({**stable, "completed": False}) == (True, "stopped early")
    assert sweep.classify({**stable, "protective_stop_time": 1.2}) == (True, "protective stop")
    implausible = {**stable, "physically_plausible": False}
    assert sweep.classify(implausible) == (True, "not physically plausible")
    unchecked = {**stable, "physically_plausible": None}  # a controller-only log
    assert sweep.classify(unchecked) == (False, "stable")
    assert sweep.classify({**stable, "residual_max_mm_s": 5.1}, threshold_mm_s=10.0)[0] is False


def test_point_scenario_activates_the_requested_dofs():
    base = sweep.sweep_scenario()
    s = sweep.point_scenario(base, "paper", 2000.0, 1.0, dofs="x,y,rz")
    assert s.controller.active_dofs == [False, False, True, True, True, False]
    for k in (2, 3, 4):
        assert s.human.stiff_stiffness[k] == 2000.0
        assert s.controller.nominal_inertia[k] == 1.0
        assert s.controller.nominal_damping[k] == pytest.approx(10.0)
        assert s.human.relaxed_stiffness[k] == base.human.relaxed_stiffness[3]
    assert s.human.stiff_stiffness[5] == base.human.stiff_stiffness[5]
    with pytest.raises(ValueError, match="dofs"):
        sweep.parse_dofs("x,w")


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
        (["sweep", "--dofs", "x,q"], "dofs"),
    ],
)
def test_sweep_cli_bad_input_exits_2(argv, word, capsys):
    with pytest.raises(SystemExit) as e:
        code = main(argv)
        raise SystemExit(code)
    assert e.value.code == 2
    assert word in capsys.readouterr().err


@pytest.mark.slow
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
        assert float(r["residual_mm_s"]) > 0
        assert r["oscillating"] in ("True", "False")
        assert r["dofs"] == "x"
    assert (out / "stability.png").stat().st_size > 1000
    result = json.loads((out / "stability.json").read_text())
    assert result["scheduler"] == cluster.scheduler_address


@pytest.mark.slow
def test_a_sweep_cell_reports_passivity():
    """Every cell carries its passivity figures, so a chart can show none was violated."""
    row = sweep.run_point(
        {
            "scenario": sweep.sweep_scenario(quick=True),
            "strategy": "paper",
            "stiffness": 2500.0,
            "inertia": 0.5,
            "threshold_mm_s": 5.0,
        }
    )
    assert row["completed"]
    assert row["passivity_violations"] == 0
    assert row["passivity_margin_min"] >= -1e-9
    assert row["deficit"] == 0.0


def test_readme_results_block_is_what_compare_writes_from_its_json():
    # the README's table is generated (compare --readme), never edited by hand
    import json
    import pathlib

    from drake_admittance import compare

    root = pathlib.Path(__file__).resolve().parents[1]
    result = json.loads((root / "docs" / "compare" / "compare.json").read_text())
    text = (root / "README.md").read_text()
    block = text[text.index(compare.README_BEGIN) : text.index(compare.README_END)]
    assert compare.summary_table(result) in block
    # and the table reads the rows: every scenario named, one data line each
    for name in result["scenarios"]:
        assert f"| `{name}` |" in block


def test_update_readme_needs_its_markers(tmp_path):
    from drake_admittance import compare

    p = tmp_path / "README.md"
    p.write_text("# no markers\n")
    result = {"rows": [], "scenarios": [], "strategies": ["paper"]}
    with pytest.raises(ValueError, match="--readme"):
        compare.update_readme(p, result)
    assert p.read_text() == "# no markers\n"
