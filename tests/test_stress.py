"""``drake-admittance stress``: randomized scenarios, the per-run checks, the worst run's YAML,
and the one-line IK warning summary of a run."""

from __future__ import annotations

import json
import logging

import numpy as np
import pytest

from drake_admittance import robot, stress
from drake_admittance.cli import main
from drake_admittance.scenario import STRATEGIES, load_scenario
from drake_admittance.simulation import _IkWarnings


@pytest.mark.slow
def test_random_scenarios_are_valid_reproducible_and_varied():
    seen_dofs, seen_faults, k_max = set(), set(), 0.0
    for seed in range(200):
        s = stress.random_scenario(seed, "paper")  # with_overrides validates it
        assert s == stress.random_scenario(seed, "paper")
        assert s.duration == stress.DURATION
        act = np.array(s.controller.active_dofs)
        assert not act[:3].any()  # translational only unless asked
        # the human acts on the active DOFs only, and the stiff arm is no softer than relaxed
        assert np.all(np.array(s.human.stiff_stiffness)[~act] == 0)
        assert np.all(np.array(s.human.stiff_stiffness) >= np.array(s.human.relaxed_stiffness))
        assert max(s.human.stiff_stiffness) <= stress.MAX_STIFFNESS
        seen_dofs.add(tuple(act))
        seen_faults.update(e.kind for e in s.faults.events)
        k_max = max(k_max, max(s.human.stiff_stiffness))
    assert len(seen_dofs) == 7  # every non-empty subset of x, y, z
    assert seen_faults == {"spike", "nan", "frozen", "bias"}
    assert k_max > 3500.0
    rot = [stress.random_scenario(seed, "paper", rotational=True) for seed in range(50)]
    assert any(any(s.controller.active_dofs[:3]) for s in rot)


def test_check_arrays_flags_violations_deficit_and_non_finite_values():
    n = 10
    good = {
        "passivity_margin": np.zeros(n),
        "port_work": np.linspace(0, 1, n),
        "deficit": np.zeros(n),
        "tank_energy": np.full(n, 2.0),
        "q": np.zeros((n, 7)),
    }
    c = stress.check_arrays(good)
    assert c["finite"] and c["passivity_violations"] == 0 and c["deficit"] == 0.0
    bad = {k: v.copy() for k, v in good.items()}
    bad["passivity_margin"][4] = -1e-6  # beyond 1e-9 (1 + |W|)
    bad["passivity_margin"][5] = -1e-10  # within the tolerance
    bad["deficit"][-1] = 0.01
    bad["q"][3, 2] = np.nan
    c = stress.check_arrays(bad)
    assert c["passivity_violations"] == 1
    assert c["passivity_margin_min"] == -1e-6
    assert c["deficit"] == 0.01
    assert not c["finite"] and c["nonfinite_arrays"] == ["q"]
    bad["passivity_margin"][6] = np.nan  # a NaN margin is a violation too
    assert stress.check_arrays(bad)["passivity_violations"] == 2


@pytest.mark.slow
def test_stress_cli_runs_every_strategy_and_writes_a_rerunnable_worst_scenario(tmp_path, capsys):
    out = tmp_path / "stress"
    n = len(STRATEGIES)  # one run of each
    code = main(["stress", "--runs", str(n), "--workers", "1", "--duration", "0.4", "--seed", "3",
                 "--out", str(out), "--json"])  # fmt: skip
    summary = json.loads(capsys.readouterr().out)
    assert code == 0
    assert summary["runs"] == n and summary["failed_runs"] == 0
    assert summary["passivity_violations"] == 0 and summary["deficit_max"] == 0.0
    assert {k for k, v in summary["by_strategy"].items() if v["runs"]} == set(STRATEGIES)
    rows = json.loads((out / "stress.json").read_text())["rows"]
    assert [r["strategy"] for r in rows] == list(STRATEGIES)
    assert all(r["finite"] and r["simulated_s"] == pytest.approx(0.4, abs=2e-3) for r in rows)
    lines = (out / "rows.jsonl").read_text().splitlines()  # written as the runs finished
    assert sorted(json.loads(x)["index"] for x in lines) == list(range(n))
    worst = load_scenario(out / "worst.yaml")
    w = summary["worst"]
    assert worst == stress.random_scenario(w["seed"], w["strategy"], duration=0.4)


def test_stress_cli_rejects_bad_arguments(tmp_path, capsys):
    assert main(["stress", "--runs", "0", "--out", str(tmp_path)]) == 2
    assert "--runs" in capsys.readouterr().err
    assert main(["stress", "--scheduler", "localhost:1", "--out", str(tmp_path)]) == 2
    assert "--scheduler" in capsys.readouterr().err


def test_diffik_messages_become_one_summary():
    """Drake's per-episode DiffIK messages (logger ``drake``) are swallowed and counted."""
    f = _IkWarnings()
    drake = logging.getLogger("drake")
    drake.addFilter(f)
    try:
        for text in (
            'Differential IK started returning status:"stuck" at time 2.48.',
            "Differential IK started finding solutions again at time 2.512.",
            'Differential IK started returning status:"stuck" at time 3.1.',
        ):
            assert not f.filter(logging.makeLogRecord({"msg": text, "name": "drake"}))
        assert f.filter(logging.makeLogRecord({"msg": "something else", "name": "drake"}))
    finally:
        drake.removeFilter(f)
    s = f.summary(t_end=3.2, period=1e-3)
    assert s == {"ticks": 32 + 100, "episodes": 2, "first_s": 2.48, "last_s": 3.2}


def _plant_log(n=50, v_peak=0.5, residual=0.0):
    """A fabricated plant log: joint 6 at ``v_peak`` rad/s at one row, a balance residual of
    ``residual`` J against a 10 J work scale."""
    v = np.zeros((n, 7))
    v[n // 2, 5] = v_peak
    return {
        "t": np.arange(n) * 1e-3, "q": np.zeros((n, 7)), "v": v, "tau": np.zeros((n, 7)),
        "human_force": np.zeros((n, 6)), "plant_energy": np.zeros(n),
        "actuation_work": np.linspace(0.0, 10.0, n), "human_work": np.zeros(n),
        "dissipated_work": np.zeros(n), "joint_limit_work": np.zeros(n),
        "plant_balance_residual": np.full(n, residual),
    }  # fmt: skip


def test_plausibility_fails_a_joint_over_its_limit_a_balance_residual_and_nan():
    s = stress.random_scenario(0, "paper")
    limit = 3.21140582  # rad/s, joint 6 of the URDF (184 deg/s)
    ok = stress.plausibility(_plant_log(v_peak=0.99 * limit), s)
    assert ok["physically_plausible"] and ok["implausible"] == []
    assert ok["max_joint_velocity_ratio"] == pytest.approx(0.99, rel=1e-6)
    fast = stress.plausibility(_plant_log(v_peak=1.01 * limit), s)
    assert not fast["physically_plausible"] and "joint 6" in fast["implausible"][0]
    # more than the documented 1 % of the work scale left in the plant balance
    assert stress.plausibility(_plant_log(residual=0.05), s)["physically_plausible"]
    assert not stress.plausibility(_plant_log(residual=0.2), s)["physically_plausible"]
    nan = _plant_log()
    nan["v"][3, 0] = np.nan
    assert not stress.plausibility(nan, s)["physically_plausible"]
    # a tolerance widens the velocity check and nothing else
    wide = stress.plausibility(_plant_log(v_peak=1.01 * limit), s, velocity_tolerance=0.02)
    assert wide["physically_plausible"]
    assert wide["max_joint_velocity_ratio"] == pytest.approx(1.01, rel=1e-6)


def _row(index, *, plausible=True, ratio=0.5, margin=1e-3):
    row = {"index": index, "seed": index, "strategy": STRATEGIES[index % len(STRATEGIES)],
           "active_dofs": "x", "faults": [], "completed": True, "error": None, "finite": True,
           "nonfinite_arrays": [], "passivity_violations": 0, "passivity_margin_min": margin,
           "deficit": 0.0, "tank_min": 1.0, "physically_plausible": plausible,
           "implausible": [] if plausible else [f"joint 1 velocity over its limit ({ratio}×)"],
           "max_joint_velocity_ratio": ratio, "plant_balance_relative": 1e-3,
           "protective_stop_time": None if plausible else 0.5, "simulated_s": 3.0}  # fmt: skip
    row["ok"] = plausible
    row["why"] = stress.failure_reasons(row)
    return row


def test_a_fabricated_implausible_row_fails_the_set_and_is_the_worst():
    """Passive (margin ≥ 0, no deficit, finite) but a joint at 105× its limit: a failure."""
    rows = [_row(0, margin=0.0), _row(1, plausible=False, ratio=105.0, margin=0.5), _row(2)]
    assert rows[1]["why"] and "physically implausible" in rows[1]["why"][0]
    assert rows[0]["why"] == []
    summary = stress.summarize(rows, seed=1)
    assert summary["failed_runs"] == 1 and summary["implausible_runs"] == 1
    assert summary["passivity_violations"] == 0 and summary["deficit_max"] == 0.0
    assert summary["worst"]["index"] == 1  # not run 0, whose margin is the smallest
    assert summary["max_joint_velocity_ratio"] == 105.0
    assert summary["by_strategy"][rows[1]["strategy"]]["implausible"] == 1
    assert summary["protective_stops"] == 1
    # of two implausible runs, the faster joint is the worse
    rows.append(_row(3, plausible=False, ratio=2.0))
    assert stress.summarize(rows)["worst"]["index"] == 1


def test_stress_cli_exits_1_on_an_implausible_run(tmp_path, monkeypatch, capsys):
    rows = [_row(0), _row(1, plausible=False, ratio=12.0)]
    monkeypatch.setattr(stress, "run_stress", lambda *a, **k: {
        **stress.summarize(rows, seed=1), "rows": rows, "worst_scenario":
        stress.random_scenario(1, rows[1]["strategy"])})  # fmt: skip
    assert main(["stress", "--runs", "2", "--out", str(tmp_path), "--quiet"]) == 1
    out = capsys.readouterr().out
    assert "1 physically implausible runs (failed)" in out and "FAILED" in out
    assert "# FAILED: physically implausible" in (tmp_path / "worst.yaml").read_text()


@pytest.mark.slow
def test_a_held_arm_is_no_longer_overpowered_by_the_hand():
    """Stress run 1000031 (``paper``, x z, 999 N/m): the stop trips at 0.137 s and holds
    the arm while the hand's intended motion runs on. An unbounded hand spring then pulls
    past 200 N, a joint's torque saturates and the arm runs away (15× a velocity limit);
    the hand at its strength (150 N) cannot overpower the held arm (docs/safety.md §4)."""
    from drake_admittance.scenario import with_overrides
    from drake_admittance.simulation import run_scenario

    s = stress.random_scenario(1_000_031, "paper", duration=0.8)

    def run(**changes):
        sc = with_overrides(s, **changes)
        r = run_scenario(sc, progress=False, chunk=sc.duration, analyze=False)
        return r.arrays, stress.plausibility(r.arrays, sc)

    a, p = run(**{"human.max_force": float("inf")})  # the hand before the fix
    assert p["protective_stop_time"] == pytest.approx(0.137, abs=0.01)
    assert not p["physically_plausible"] and p["max_joint_velocity_ratio"] > 2.0
    assert p["max_human_force_N"] > 200.0
    a, p = run()
    assert p["protective_stop_time"] == pytest.approx(0.137, abs=0.01)  # the same trip
    assert p["physically_plausible"], p["implausible"]
    assert p["max_joint_velocity_ratio"] <= 0.95
    assert np.linalg.norm(a["human_force"][:, 3:], axis=1).max() <= 150.0 * (1 + 1e-12)
    # braked and held: the held arm yields to the hand only by the position loop's joint
    # compliance (the light wrist most: ≈ 0.07 rad under the capped 150 N), never runs off
    k = int(np.searchsorted(a["t"], p["protective_stop_time"]))
    bound = s.robot.stop_velocity_fraction * robot.QDOT_LIMIT_RAD_S
    q_stop = a["q"][k] + np.clip(a["v"][k], -bound, bound) * s.robot.stop_braking_time / 2
    later = a["t"] > p["protective_stop_time"] + s.robot.stop_braking_time
    assert np.abs(a["q"][later] - q_stop).max() < 0.1  # rad
    assert np.max(np.abs(a["v"][later]) / robot.QDOT_LIMIT_RAD_S) < 0.3
    assert np.all(np.abs(a["tau"][later]) < 0.99 * robot.TAU_LIMIT_NM)  # never overpowered
    assert stress.check_arrays(a)["passivity_violations"] == 0
