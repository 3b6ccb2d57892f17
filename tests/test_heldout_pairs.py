"""The held-out pairs in ``benchmarks/heldout/`` are what a user would write: each loads under
the scenario schema's rules, and each calibration run is the relaxed twin of its stiffening
scenario (same arm when relaxed, same hand motion, same active DOFs and nominal robot), long
enough for ``tune``, with the tuned ε where the selected strategy reads it."""

import pathlib

import pytest

from drake_admittance.scenario import load_scenario

PAIRS = pathlib.Path(__file__).resolve().parents[1] / "benchmarks" / "heldout"
NAMES = sorted(p.stem for p in PAIRS.glob("h*.yaml") if not p.stem.endswith("_calibration"))


def test_there_are_held_out_pairs():
    assert len(NAMES) >= 22


@pytest.mark.parametrize("name", NAMES)
def test_calibration_run_is_the_relaxed_twin_of_its_stiffening_scenario(name):
    s = load_scenario(str(PAIRS / f"{name}.yaml"))
    c = load_scenario(str(PAIRS / f"{name}_calibration.yaml"))
    assert s.human.episodes and not c.human.episodes
    assert c.human.relaxed_stiffness == s.human.relaxed_stiffness
    assert c.human.stiff_stiffness == c.human.relaxed_stiffness
    assert c.human.motion.amplitudes == s.human.motion.amplitudes
    assert c.human.motion.frequencies == s.human.motion.frequencies
    assert c.duration >= c.human.motion.ramp_in + 60.0
    assert not c.controller.adaptation and s.controller.adaptation
    for field in ("active_dofs", "weights", "nominal_inertia", "nominal_damping"):
        assert getattr(c.controller, field) == getattr(s.controller, field), field
    assert s.controller.strategy == "robust"
    assert s.controller.threshold == s.controller.strategy_thresholds["robust"]
    assert s.controller.strategy_thresholds["paper"] != s.controller.threshold
