"""Scenario dataclasses: ``with_overrides`` returns an independent copy."""

import dataclasses
import math

import pytest

from drake_admittance.scenario import Episode, load_scenario, with_overrides


def _mutable_ids(obj, path="") -> dict:
    """id → dotted path of every list and dataclass instance reachable from ``obj``."""
    found = {}
    if dataclasses.is_dataclass(obj):
        found[id(obj)] = path or "<root>"
        for f in dataclasses.fields(obj):
            found.update(_mutable_ids(getattr(obj, f.name), f"{path}.{f.name}".lstrip(".")))
    elif isinstance(obj, list):
        found[id(obj)] = path
        for k, v in enumerate(obj):
            found.update(_mutable_ids(v, f"{path}[{k}]"))
    return found


def test_with_overrides_leaves_the_original_alone():
    s = load_scenario("fig2")
    assert s.human.motion.ramp_in == 1.0
    t = with_overrides(s, **{"human.motion.ramp_in": 2.5, "controller.observer.window": 64})
    assert t.human.motion.ramp_in == 2.5 and t.controller.observer.window == 64
    assert s.human.motion.ramp_in == 1.0
    assert s.controller.observer.window == 128


def test_with_overrides_shares_no_mutable_part_with_the_original():
    s = load_scenario("fig2")
    assert s.human.episodes, "fig2 has episodes: the test needs nested lists to compare"
    t = with_overrides(s, duration=1.0)
    shared = set(_mutable_ids(s)) & set(_mutable_ids(t))
    assert not shared, [_mutable_ids(t)[i] for i in shared]
    t.human.episodes.append(Episode())
    t.human.episodes[0].start = 99.0
    t.controller.active_dofs[0] = True
    assert len(s.human.episodes) == 2 and s.human.episodes[0].start == 2.0
    assert s.controller.active_dofs[0] is False


def test_with_overrides_copies_the_values_it_sets():
    s = load_scenario("fig2")
    episodes = [Episode(start=1.0)]
    t = with_overrides(s, **{"human.episodes": episodes})
    episodes[0].start = 5.0
    assert t.human.episodes[0].start == 1.0


def test_with_overrides_rejects_unknown_fields_and_bad_values():
    s = load_scenario("fig2")
    with pytest.raises(ValueError, match="human.motion.nope: no such scenario field"):
        with_overrides(s, **{"human.motion.nope": 1})
    with pytest.raises(ValueError, match="duration"):
        with_overrides(s, duration=-1.0)
    assert s.duration == 12.0


# --- one home for validation: the core's rules, named by the scenario field ---------------

BAD_FIELDS = [
    ({"controller.period": 0.0}, "controller.period: must be positive"),
    ({"controller.active_dofs": [False] * 6}, "controller.active_dofs: at least one"),
    ({"controller.nominal_inertia": [0.05] * 3 + [0.0, 0.5, 0.5]},
     "controller.nominal_inertia: every component must be positive"),
    ({"controller.weights": [0, 0, 0, 0.5, 0, 0]}, "controller.weights: must sum to 1"),
    ({"controller.forgetting_factor": 1.5}, "controller.forgetting_factor: β must lie in (0, 1]"),
    ({"controller.acceleration_bounds": [1, 1, 1, 1, 1, -1]},
     "controller.acceleration_bounds: every component must be positive"),
    ({"controller.initial_energy": 5.0}, "controller.initial_energy: must lie in (δ, T̄]"),
    ({"controller.heuristic.threshold": 0.0}, "controller.heuristic.threshold: must be positive"),
    ({"controller.observer.decay": 1.0}, "controller.observer.decay: must lie in [0, 1)"),
    ({"controller.observer.window": 4}, "controller.observer.window: must be an integer ≥ 8"),
    ({"controller.observer.sample_rate": 300.0}, "controller.observer.sample_rate: must be"),
    ({"controller.observer.sample_rate": 0.0}, "controller.observer.sample_rate: must be"),
    ({"controller.wrench_limit": [10, 10, 10, 0, 100, 100]},
     "controller.wrench_limit: every component must be positive"),
    ({"controller.fault_recovery_ticks": -1},
     "controller.fault_recovery_ticks: must be an integer ≥ 0"),
]  # fmt: skip


@pytest.mark.parametrize(("changes", "message"), BAD_FIELDS, ids=lambda x: str(x)[:40])
def test_core_rules_are_reported_with_the_dotted_scenario_field(changes, message):
    s = load_scenario("fig2")
    with pytest.raises(ValueError) as e:
        with_overrides(s, **changes)
    assert str(e.value).startswith(message), str(e.value)


def test_weights_written_as_rounded_thirds_mean_thirds():
    """``[0.3333] * 3`` is what a user writes for three DOFs: accepted, and normalized so that
    eq. (22) never spends more than the tank's energy (Σα = 1); a sum off by more than
    rounding is a mistake."""
    from drake_admittance.params import core_params

    s = with_overrides(
        load_scenario("xyz"), **{"controller.weights": [0, 0, 0, 0.3333, 0.3333, 0.3333]}
    )
    w = core_params(s).adapter.weights
    assert math.isclose(math.fsum(w), 1.0, abs_tol=1e-15)
    assert w[3] == w[4] == w[5] and w[:3] == (0, 0, 0)
    with pytest.raises(ValueError, match="controller.weights: must sum to 1"):
        with_overrides(s, **{"controller.weights": [0, 0, 0, 0.33, 0.33, 0.33]})


def test_weights_default_to_an_equal_split_over_the_active_dofs():
    from drake_admittance.params import core_params

    s = with_overrides(
        load_scenario("fig2"), **{"controller.active_dofs": [False, False, True, True, True, False]}
    )
    assert s.controller.weights is None
    assert core_params(s).adapter.weights == (0, 0, 1 / 3, 1 / 3, 1 / 3, 0)


def test_weights_that_eq_22_cannot_use_are_logged_once(caplog):
    from drake_admittance.core import adapter
    from drake_admittance.params import core_params

    adapter._warn_unspent_weights.cache_clear()

    base = load_scenario("fig2")
    s = with_overrides(
        base,
        **{
            "controller.active_dofs": [False, False, False, True, True, False],
            "controller.weights": [0, 0, 0, 0.5, 0, 0.5],
        },
    )
    with caplog.at_level("WARNING", logger="drake_admittance.core.adapter"):
        core_params(s)
        core_params(s)
    messages = [r.getMessage() for r in caplog.records]
    assert any("z 0.5 on inactive DOFs" in m for m in messages), messages
    assert any("active DOF(s) y have weight 0" in m for m in messages), messages
    assert len(messages) <= 2  # once per distinct weights and active DOFs, not per build
    caplog.clear()
    with caplog.at_level("WARNING", logger="drake_admittance.core.adapter"):
        core_params(base)
    assert not caplog.records


def test_fault_event_rules_name_the_event():
    from drake_admittance.scenario import FaultEvent

    s = load_scenario("fig2")
    bad = [FaultEvent(kind="bias", start=1.0, direction=[0, 0, 0, 1, 0])]
    with pytest.raises(ValueError, match=r"^faults\.events\[0\]\.direction: expected 6"):
        with_overrides(s, **{"faults.events": bad})


def test_core_params_are_the_scenarios_values():
    from drake_admittance.params import core_params

    s = load_scenario("fig2")
    c = s.controller
    p = core_params(s)
    assert p.admittance.period == c.period and p.tank.max_energy == c.max_energy
    assert p.detector.threshold == c.threshold
    ratio = [d / m for d, m in zip(c.nominal_damping, c.nominal_inertia, strict=True)]
    assert list(p.detector.damping_ratio) == ratio
    assert p.observer.sample_period == 1 / c.observer.sample_rate
    assert p.guard.recovery_ticks == c.fault_recovery_ticks


def test_with_strategy_takes_the_strategys_own_threshold():
    from drake_admittance.scenario import load_scenario, with_strategy

    s = load_scenario("fig2")
    eps = s.controller.strategy_thresholds
    assert set(eps) >= {"paper", "robust"}
    assert with_strategy(s, "robust").controller.threshold == eps["robust"]
    assert with_strategy(s, "paper").controller.threshold == eps["paper"]
    # a strategy the scenario carries no ε for keeps the scenario's threshold
    assert with_strategy(s, "observer").controller.threshold == s.controller.threshold
    assert with_strategy(s, "fixed").controller.adaptation is False
    assert s.controller.strategy == "paper"  # the original is untouched


def test_fig2_paper_threshold_is_its_own_tuned_value():
    # the reproduction: fig2's own ε is the paper's (lognormal) ε its calibration gives
    from drake_admittance.scenario import load_scenario

    c = load_scenario("fig2").controller
    assert c.strategy_thresholds["paper"] == c.threshold


@pytest.mark.parametrize(
    "value, rule",
    [({"nonsense": 0.1}, "keys must be strategies"), ({"robust": -1.0}, "must be > 0")],
)
def test_bad_strategy_thresholds_are_named(value, rule):
    from drake_admittance.scenario import load_scenario, with_overrides

    with pytest.raises(ValueError, match="controller.strategy_thresholds") as e:
        with_overrides(load_scenario("fig2"), **{"controller.strategy_thresholds": value})
    assert rule in str(e.value)
