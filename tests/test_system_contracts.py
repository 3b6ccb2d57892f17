"""The four controller LeafSystems' shared contract, device-under-test style: port names
and sizes, no direct feedthrough, one periodic update at offset 0, state outputs, and
constructors that reject bad arguments naming them (docs/design.md §Controller blocks).
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import (
    ALPHA,
    D0,
    DELTA,
    M0,
    MBAR,
    RD,
    TBAR,
    XD,
    XDD,
    adapter,
    admittance,
    detector,
    fix_random,
    tank,
    tick,
)
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import PortDataType

# --- ports, feedthrough, timing ---------------------------------------------------------

PORTS = {
    "admittance": (
        admittance,
        [("wrench", 6), ("inertia", 6), ("damping", 6), ("stopped", 1), ("measured_pose", 12)],
        [
            ("pose", None),
            ("pose_vector", 12),
            ("velocity", 6),
            ("acceleration", 6),
            ("kinetic_energy", 1),
        ],
    ),
    "tank": (
        tank,
        [("velocity", 6), ("inertia", 6), ("damping", 6)],
        [("energy", 1), ("deficit", 1)],
    ),
    "detector": (
        detector,
        [
            ("reference_velocity", 6),
            ("reference_acceleration", 6),
            ("measured_velocity", 6),
            ("measured_acceleration", 6),
            ("stopped", 1),
        ],
        [("index", 1), ("detected", 1)],
    ),
    "adapter": (
        adapter,
        [("detected", 1), ("tank_energy", 1), ("velocity", 6), ("stopped", 1)],
        [("inertia", 6), ("damping", 6)],
    ),
}


@pytest.mark.parametrize("which", list(PORTS))
def test_port_names_and_sizes_are_the_spec(which):
    make, inputs, outputs = PORTS[which]
    system = make()
    got_in = [
        (system.get_input_port(i).get_name(), system.get_input_port(i).size())
        for i in range(system.num_input_ports())
    ]
    assert got_in == inputs
    assert all(
        system.get_input_port(i).get_data_type() == PortDataType.kVectorValued
        for i in range(system.num_input_ports())
    )
    got_out = []
    for i in range(system.num_output_ports()):
        port = system.get_output_port(i)
        if port.get_data_type() == PortDataType.kAbstractValued:
            got_out.append((port.get_name(), None))
        else:
            got_out.append((port.get_name(), port.size()))
    assert got_out == outputs


@pytest.mark.parametrize("which", list(PORTS))
def test_no_direct_feedthrough(which):
    system = PORTS[which][0]()
    assert not system.HasAnyDirectFeedthrough()
    for i in range(system.num_input_ports()):
        for o in range(system.num_output_ports()):
            assert not system.HasDirectFeedthrough(i, o)


@pytest.mark.parametrize("which", list(PORTS))
@pytest.mark.parametrize("period", [1e-3, 2.5e-3])
def test_unique_periodic_update_with_period_and_zero_offset(which, period):
    system = PORTS[which][0](period=period)
    attr = system.GetUniquePeriodicDiscreteUpdateAttribute()
    assert attr is not None
    assert attr.period_sec() == period
    assert attr.offset_sec() == 0.0


@pytest.mark.parametrize("which", list(PORTS))
def test_outputs_hold_state_until_the_update(which):
    """State outputs: changing inputs alone changes no output."""
    system = PORTS[which][0]()
    context = system.CreateDefaultContext()
    rng = np.random.default_rng(8)
    fix_random(system, context, rng)
    tick(system, context)

    def snapshot():
        vals = []
        for o in range(system.num_output_ports()):
            v = system.get_output_port(o).Eval(context)
            vals.append(v.GetAsMatrix4() if isinstance(v, RigidTransform) else np.array(v))
        return vals

    before = snapshot()
    fix_random(system, context, rng)
    for a, b in zip(before, snapshot(), strict=True):
        assert np.array_equal(a, b)
    tick(system, context)
    assert any(not np.array_equal(a, b) for a, b in zip(before, snapshot(), strict=True))


# --- constructor validation (docs/design.md §Controller blocks) -----------------------------------


def _bad(vec, j, value):
    out_ = list(vec)
    out_[j] = value
    return out_


CONSTRUCTOR_CASES = [
    (admittance, "period", 0.0),
    (admittance, "period", -1e-3),
    (admittance, "period", np.nan),
    (admittance, "active_dofs", (True,) * 5),
    (admittance, "active_dofs", (False,) * 6),
    (admittance, "initial_pose", np.eye(4)),
    (tank, "initial_energy", DELTA),
    (tank, "initial_energy", TBAR * 1.01),
    (tank, "initial_energy", np.nan),
    (tank, "min_energy", 0.0),
    (tank, "min_energy", TBAR),
    (tank, "min_energy", np.nan),
    (tank, "max_energy", -1.0),
    (tank, "max_energy", np.inf),
    (tank, "period", 0.0),
    (detector, "threshold", 0.0),
    (detector, "threshold", np.nan),
    (detector, "velocity_bounds", _bad(XD, 1, 0.0)),
    (detector, "velocity_bounds", XD[:3]),
    (detector, "acceleration_bounds", _bad(XDD, 2, -1.0)),
    (detector, "acceleration_bounds", _bad(XDD, 2, np.nan)),
    (detector, "damping_ratio", _bad(RD, 0, 0.0)),
    (detector, "damping_ratio", np.r_[RD, 1.0]),
    (detector, "period", -1.0),
    (detector, "active_dofs", [1, 0, 1]),
    (adapter, "nominal_inertia", _bad(M0, 3, 0.0)),
    (adapter, "nominal_inertia", _bad(M0, 3, np.nan)),
    (adapter, "nominal_damping", _bad(D0, 3, -5.0)),
    (adapter, "nominal_damping", D0[:5]),
    (adapter, "weights", _bad(ALPHA, 3, -0.5)),
    (adapter, "weights", [1.0] * 6),
    (adapter, "weights", _bad(ALPHA, 3, np.nan)),
    (adapter, "velocity_bounds", _bad(XD, 3, 0.0)),
    (adapter, "max_inertia_step", _bad(MBAR, 3, 0.0)),
    (adapter, "max_inertia_step", MBAR[:2]),
    (adapter, "forgetting_factor", 0.0),
    (adapter, "forgetting_factor", 1.5),
    (adapter, "forgetting_factor", np.nan),
    (adapter, "min_energy", 0.0),
    (adapter, "min_energy", -0.1),
    (adapter, "period", 0.0),
    (adapter, "active_dofs", (False,) * 6),
]


@pytest.mark.parametrize(
    ("make", "name", "value"),
    CONSTRUCTOR_CASES,
    ids=[f"{m.__name__}-{n}-{i}" for i, (m, n, _) in enumerate(CONSTRUCTOR_CASES)],
)
def test_constructors_reject_invalid_arguments(make, name, value):
    with pytest.raises(ValueError, match=name):
        make(**{name: value})


def test_abstract_pose_port_allocates_a_rigid_transform():
    system = admittance()
    value = system.GetOutputPort("pose").Allocate()
    assert isinstance(value, AbstractValue)
    assert isinstance(value.get_value(), RigidTransform)
