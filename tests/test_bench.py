"""``drake-admittance bench`` on a short run, and the plant-only floor it compares with."""

import json
import time

import pytest

from drake_admittance.cli import main


@pytest.mark.slow
def test_plant_only_holds_the_constant_reference():
    from drake_admittance.benchmarks import measure_plant_only

    t0 = time.perf_counter()
    r = measure_plant_only(duration=0.5)
    outer_wall = time.perf_counter() - t0
    assert r["simulated_s"] == 0.5
    # timed inside the call: no longer than the call itself, so the factor is at least ours
    assert 0 < r["wall_s"] <= outer_wall
    assert r["real_time_factor"] >= 0.5 / outer_wall
    # inverse dynamics with gravity: the arm stays at q(0) to well under a milliradian
    assert r["final_position_error_rad"] < 1e-3


@pytest.mark.slow
def test_bench_json_reports_every_figure(capsys):
    argv = ["bench", "--json", "--duration", "0.3", "--no-statsmodels"]
    argv += ["--ticks", "2000", "--tune-samples", "60000", "--breakdown-duration", "0.2"]
    assert main(argv + ["--repeats", "2"]) == 0
    fig = json.loads(capsys.readouterr().out)
    for key in (
        "rtf_full",
        "rtf_plant_only",
        "overhead_ratio",
        "core_tick_us_median",
        "core_tick_us_p99",
        "tune_600k_s",
    ):
        assert fig[key] > 0, key
    assert fig["simulated_s"] == pytest.approx(0.3)
    # measured in one run: the whole loop does the plant's work and the controller's on top
    assert fig["overhead_ratio"] > 1.0
    assert fig["rtf_full"] < fig["rtf_plant_only"]
    # a core tick fits easily into the 1 ms control period it has to run in
    assert fig["core_tick_us_median"] < 1000.0
    assert fig["tune_600k_statsmodels_s"] is None and fig["tuning_speedup"] is None
    assert fig["statsmodels"] == "skipped (--no-statsmodels)"
    assert fig["completed"] is True and fig["ik"] == "dls"
    assert fig["overhead_ratio_cpu"] == pytest.approx(fig["cpu_full_s"] / fig["cpu_plant_only_s"])
    # each side's figure is its fastest of the interleaved repeats, recomputed from the runs
    assert fig["repeats"] == 2 and len(fig["wall_full_s_runs"]) == 2
    assert fig["wall_full_s"] == min(fig["wall_full_s_runs"])
    assert fig["wall_plant_only_s"] == min(fig["wall_plant_only_s_runs"])
    assert fig["cpu_plant_only_s"] == min(fig["cpu_plant_only_s_runs"])
    assert fig["overhead_ratio"] == pytest.approx(
        min(fig["wall_full_s_runs"]) / min(fig["wall_plant_only_s_runs"])
    )
    b = fig["breakdown"]
    assert b["ticks"] == 200
    # every Python system of the loop has its share, and the shares add up to the tick
    expected = {"admittance", "tank", "detector", "adapter", "human", "ee_sensor", "wrench_guard",
                "passivity_monitor", "diffik", "protective_stop"}  # fmt: skip
    assert set(b["systems"]) == expected
    assert all(us > 0 for us in b["systems"].values())
    assert b["python_us"] + b["rest_us"] == pytest.approx(b["tick_us"])
    assert 0 < b["python_us"] < b["tick_us"]


def test_bench_says_when_statsmodels_is_missing(monkeypatch):
    import importlib.util

    from drake_admittance.commands import bench

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "statsmodels" else real(name)
    )
    status = bench._statsmodels_status(True)
    assert status.startswith("not installed") and "drake_admittance[bench]" in status


@pytest.mark.slow
def test_breakdown_instrumentation_is_removed_afterwards():
    """The timers wrap the classes only while the measured loop is built."""
    from drake_admittance.benchmarks import measure_breakdown
    from drake_admittance.systems import AdmittanceModel

    before = AdmittanceModel._update
    r = measure_breakdown(duration=0.05)
    assert AdmittanceModel._update is before
    assert r["ticks"] == 50 and "admittance" in r["systems"]


def test_bench_rejects_bad_arguments(capsys):
    assert main(["bench", "--ticks", "0"]) == 2
    assert "--ticks" in capsys.readouterr().err
    assert main(["bench", "--repeats", "0"]) == 2
    assert "--repeats" in capsys.readouterr().err


@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")
@pytest.mark.parametrize(
    "value, ok",
    [
        ([1.0, -2.0, 3.0, 0.0, 5.0, 6.0], True),
        ([1e200, -1e200, 0, 0, 0, 0], True),  # v·v overflows, entries are finite
        ([0, 0, 0, float("inf"), 0, 0], False),
        ([0, 0, 0, float("-inf"), float("inf"), 0], False),
        ([float("nan"), 0, 0, 0, 0, 0], False),
    ],
)
def test_checked_fast_path_keeps_the_finite_rule(value, ok):
    """``checked``'s v·v shortcut (a hot-path optimization) accepts exactly finite inputs."""
    import numpy as np
    from pydrake.systems.framework import LeafSystem

    from drake_admittance.systems._common import NonFiniteInputError, checked

    s = LeafSystem()
    port = s.DeclareVectorInputPort("u", 6)
    ctx = s.CreateDefaultContext()
    port.FixValue(ctx, np.array(value, dtype=float))
    if ok:
        np.testing.assert_array_equal(checked(s, port, ctx), value)
    else:
        with pytest.raises(NonFiniteInputError, match="'u'"):
            checked(s, port, ctx)
