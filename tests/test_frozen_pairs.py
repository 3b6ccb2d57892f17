"""The frozen test sets (``benchmarks/frozen/``, ``frozen_g/`` to ``frozen_k/``, each
written before the design it judges and never edited) are
what a user would write: each pair loads under the scenario schema's rules, and each
calibration run is the relaxed twin of its stiffening scenario (same arm when relaxed, same
hand motion, same robot, position loop, sensor delay, active DOFs and nominal admittance),
long enough for ``tune``."""

import pathlib

import pytest

from drake_admittance.scenario import load_scenario

BENCH = pathlib.Path(__file__).resolve().parents[1] / "benchmarks"
SETS = {"frozen": "f", "frozen_g": "g", "frozen_h": "h", "frozen_i": "i", "frozen_j": "j",
        "frozen_k": "k"}
PAIRS = [
    (d, p.stem)
    for d, prefix in SETS.items()
    for p in sorted((BENCH / d).glob(f"{prefix}*.yaml"))
    if not p.stem.endswith("_calibration")
]


@pytest.mark.parametrize("folder", sorted(SETS))
def test_each_set_has_at_least_eight_pairs(folder):
    assert sum(1 for d, _ in PAIRS if d == folder) >= 8


@pytest.mark.parametrize(("folder", "name"), PAIRS)
def test_calibration_run_is_the_relaxed_twin_of_its_stiffening_scenario(folder, name):
    s = load_scenario(str(BENCH / folder / f"{name}.yaml"))
    c = load_scenario(str(BENCH / folder / f"{name}_calibration.yaml"))
    assert s.human.episodes and not c.human.episodes
    assert c.human.relaxed_stiffness == s.human.relaxed_stiffness
    assert c.human.stiff_stiffness == c.human.relaxed_stiffness
    assert s.human.stiff_stiffness != s.human.relaxed_stiffness
    assert c.human.motion.amplitudes == s.human.motion.amplitudes
    assert c.human.motion.frequencies == s.human.motion.frequencies
    assert c.duration >= c.human.motion.ramp_in + 60.0
    assert not c.controller.adaptation and s.controller.adaptation
    assert c.robot == s.robot
    assert c.sensor.delay_ticks == s.sensor.delay_ticks and c.sensor.seed != s.sensor.seed
    for field in ("active_dofs", "weights", "nominal_inertia", "nominal_damping", "period"):
        assert getattr(c.controller, field) == getattr(s.controller, field), field
