"""Scenario dataclasses: ``with_overrides`` returns an independent copy."""

import dataclasses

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
