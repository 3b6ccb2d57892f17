"""``OscillationDetector`` device under test against the core and eq. (9)
(docs/design.md §Detector).
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import (
    NAN6,
    RD,
    XD,
    XDD,
    H,
    detector,
    fix,
    fix_random,
    out,
    tick,
)

from drake_admittance import core
from drake_admittance.systems import NonFiniteInputError

# --- OscillationDetector --------------------------------------------------------------


@pytest.mark.parametrize("active", [(True,) * 6, (False, False, False, True, False, False)])
def test_detector_update_matches_core_and_formula(active):
    rng = np.random.default_rng(11)
    system = detector(active_dofs=active, threshold=2.0)
    context = system.CreateDefaultContext()
    assert out(system, context, "index")[0] == 0.0
    assert out(system, context, "detected")[0] == 0.0
    params = core.DetectorParams(2.0, XD, XDD, RD, H, active)
    seen = set()
    for _ in range(300):
        rv, ra, mv, ma = (rng.normal(0, 0.08, 6) for _ in range(4))
        fix(
            system,
            context,
            reference_velocity=rv,
            reference_acceleration=ra,
            measured_velocity=mv,
            measured_acceleration=ma,
        )
        tick(system, context)
        psi, det = core.detection_index(params, rv, ra, mv, ma)
        mask = np.array(active, float)
        formula = np.sqrt(np.sum((mask * ((ra - ma) / XDD + RD * (rv - mv) / XD)) ** 2))
        assert out(system, context, "index")[0] == pytest.approx(psi, rel=1e-12)
        assert out(system, context, "index")[0] == pytest.approx(formula, rel=1e-9)
        flag = out(system, context, "detected")[0]
        assert flag == (1.0 if formula > 2.0 else 0.0)
        seen.add(flag)
    assert seen == {0.0, 1.0}


def test_detector_rejects_non_finite_inputs():
    system = detector()
    for port in (
        "reference_velocity",
        "reference_acceleration",
        "measured_velocity",
        "measured_acceleration",
    ):
        context = system.CreateDefaultContext()
        fix_random(system, context, np.random.default_rng(0))
        fix(system, context, **{port: NAN6})
        with pytest.raises(NonFiniteInputError, match=f"'{port}'"):
            system.EvalUniquePeriodicDiscreteUpdate(context)
