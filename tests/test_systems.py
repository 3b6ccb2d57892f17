"""The four controller LeafSystems, device-under-test style (docs/design.md §Conventions,
§Controller blocks).

Each system gets a default context, fixed input values and ``EvalUniquePeriodicDiscreteUpdate``;
the result is written back with ``SetDiscreteState`` and read through the output ports, then
compared with the pure-numpy core step. A small Diagram of all four runs in a ``Simulator``
against a Python loop of the core steps, and stops cleanly on a non-finite wrench.
"""

from __future__ import annotations

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem, PortDataType
from scipy.spatial.transform import Rotation

from drake_admittance import core
from drake_admittance.systems import (
    AdmittanceModel,
    EnergyTank,
    InvalidInputError,
    NonFiniteInputError,
    OscillationDetector,
    ParameterAdapter,
)

H = 1e-3
M0 = np.array([0.05, 0.06, 0.07, 0.5, 0.8, 1.2])
D0 = np.array([0.4, 0.5, 0.6, 5.0, 7.0, 9.0])
RD = D0 / M0
ALPHA = [0.02, 0.03, 0.05, 0.5, 0.2, 0.2]
XD = np.array([1.0, 1.2, 1.4, 0.5, 0.6, 0.7])
XDD = np.array([10.0, 12.0, 14.0, 5.0, 6.0, 7.0])
MBAR = [1.0, 1.0, 1.0, 5.0, 5.0, 5.0]
T0, DELTA, TBAR = 1.0, 0.1, 2.0
NAN6 = np.full(6, np.nan)


def admittance(**kw):
    return AdmittanceModel(**{"period": H, **kw})


def tank(**kw):
    return EnergyTank(
        **{"initial_energy": T0, "min_energy": DELTA, "max_energy": TBAR, "period": H, **kw}
    )


def detector(**kw):
    args = {
        "threshold": 0.5,
        "velocity_bounds": XD,
        "acceleration_bounds": XDD,
        "damping_ratio": RD,
        "period": H,
    }
    return OscillationDetector(**{**args, **kw})


def adapter(**kw):
    args = {
        "nominal_inertia": M0,
        "nominal_damping": D0,
        "weights": ALPHA,
        "velocity_bounds": XD,
        "max_inertia_step": MBAR,
        "forgetting_factor": 0.99,
        "min_energy": DELTA,
        "period": H,
    }
    return ParameterAdapter(**{**args, **kw})


def fix(system, context, **values):
    for name, value in values.items():
        system.GetInputPort(name).FixValue(context, np.atleast_1d(np.asarray(value, float)))


def tick(system, context):
    """One periodic update, written back into ``context``."""
    xd = system.EvalUniquePeriodicDiscreteUpdate(context)
    context.SetDiscreteState(xd)
    context.SetTime(context.get_time() + H)


def out(system, context, name):
    return system.GetOutputPort(name).Eval(context)


# --- ports, feedthrough, timing ---------------------------------------------------------

PORTS = {
    "admittance": (
        admittance,
        [("wrench", 6), ("inertia", 6), ("damping", 6)],
        [("pose", None), ("velocity", 6), ("acceleration", 6), ("kinetic_energy", 1)],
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
        ],
        [("index", 1), ("detected", 1)],
    ),
    "adapter": (
        adapter,
        [("detected", 1), ("tank_energy", 1), ("velocity", 6)],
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


def _fix_all(system, context, rng):
    for i in range(system.num_input_ports()):
        port = system.get_input_port(i)
        port.FixValue(context, rng.uniform(0.5, 1.5, port.size()))


@pytest.mark.parametrize("which", list(PORTS))
def test_outputs_hold_state_until_the_update(which):
    """State outputs: changing inputs alone changes no output."""
    system = PORTS[which][0]()
    context = system.CreateDefaultContext()
    rng = np.random.default_rng(8)
    _fix_all(system, context, rng)
    tick(system, context)

    def snapshot():
        vals = []
        for o in range(system.num_output_ports()):
            v = system.get_output_port(o).Eval(context)
            vals.append(v.GetAsMatrix4() if isinstance(v, RigidTransform) else np.array(v))
        return vals

    before = snapshot()
    _fix_all(system, context, rng)
    for a, b in zip(before, snapshot(), strict=True):
        assert np.array_equal(a, b)
    tick(system, context)
    assert any(not np.array_equal(a, b) for a, b in zip(before, snapshot(), strict=True))


# --- AdmittanceModel ------------------------------------------------------------------


def test_admittance_default_outputs_are_at_rest():
    X = RigidTransform(RollPitchYaw(0.1, 0.2, 0.3), [0.4, 0.5, 0.6])
    system = admittance(initial_pose=X)
    context = system.CreateDefaultContext()
    assert np.array_equal(out(system, context, "velocity"), np.zeros(6))
    assert np.array_equal(out(system, context, "acceleration"), np.zeros(6))
    assert np.array_equal(out(system, context, "kinetic_energy"), [0.0])
    pose = out(system, context, "pose")
    assert isinstance(pose, RigidTransform)
    assert np.allclose(pose.GetAsMatrix4(), X.GetAsMatrix4(), atol=1e-15)


@pytest.mark.parametrize("active", [(True,) * 6, (False, False, False, True, False, False)])
def test_admittance_update_matches_core_step(active):
    rng = np.random.default_rng(9)
    X0 = RigidTransform(RollPitchYaw(-0.3, 0.2, 0.9), [0.1, -0.2, 0.7])
    system = admittance(active_dofs=active, initial_pose=X0)
    context = system.CreateDefaultContext()
    params = core.AdmittanceParams(H, active)
    state = core.admittance_initial_state(X0.translation(), X0.rotation().matrix())
    for _ in range(300):
        F = rng.uniform(-5, 5, 6)
        m = M0 * rng.uniform(1, 2, 6)
        d = D0 * rng.uniform(1, 2, 6)
        fix(system, context, wrench=F, inertia=m, damping=d)
        tick(system, context)
        state = core.admittance_step(params, state, F, m, d)
        assert np.allclose(out(system, context, "velocity"), state.velocity, rtol=1e-12, atol=0)
        assert np.allclose(
            out(system, context, "acceleration"), state.acceleration, rtol=1e-12, atol=1e-12
        )
        assert out(system, context, "kinetic_energy")[0] == pytest.approx(
            state.kinetic_energy, rel=1e-12
        )
        pose = out(system, context, "pose")
        assert np.allclose(pose.translation(), state.p_WE, rtol=0, atol=1e-12)
        assert np.allclose(pose.rotation().matrix(), state.R_WE, rtol=0, atol=1e-12)
    # and, independently of the core: the rotation is exp(h[w]×) R, the velocity eq. (4)
    F, m, d = np.full(6, 2.0), M0, D0
    fix(system, context, wrench=F, inertia=m, damping=d)
    v, R = out(system, context, "velocity").copy(), out(system, context, "pose").rotation()
    tick(system, context)
    v1 = out(system, context, "velocity")
    expected = (m * v + H * F) / (m + H * d) * np.array(active, float)
    assert np.allclose(v1, expected, rtol=1e-12, atol=0)
    R1 = Rotation.from_rotvec(H * v1[:3]).as_matrix() @ R.matrix()
    assert np.allclose(out(system, context, "pose").rotation().matrix(), R1, atol=1e-12)
    if not all(active):
        assert np.array_equal(v1[[0, 1, 2, 4, 5]], np.zeros(5))


def test_set_initial_pose_sets_the_pose_and_zeroes_motion():
    system = admittance()
    context = system.CreateDefaultContext()
    fix(system, context, wrench=np.ones(6), inertia=M0, damping=D0)
    for _ in range(5):
        tick(system, context)
    assert np.any(out(system, context, "velocity") != 0)
    X = RigidTransform(RotationMatrix(RollPitchYaw(0.5, -0.4, 0.3)), [1.0, 2.0, 3.0])
    system.set_initial_pose(context, X)
    assert np.allclose(out(system, context, "pose").GetAsMatrix4(), X.GetAsMatrix4(), atol=1e-15)
    assert np.array_equal(out(system, context, "velocity"), np.zeros(6))
    assert np.array_equal(out(system, context, "acceleration"), np.zeros(6))
    assert out(system, context, "kinetic_energy")[0] == 0.0
    # the next update starts from X at rest
    tick(system, context)
    v = out(system, context, "velocity")
    assert np.allclose(v, H / (M0 + H * D0), rtol=1e-12)
    p = out(system, context, "pose").translation()
    assert np.allclose(p, X.translation() + H * v[3:], atol=1e-15)
    # a fresh context is unaffected (per-context setting)
    fresh = system.CreateDefaultContext()
    assert np.allclose(out(system, fresh, "pose").GetAsMatrix4(), np.eye(4))


@pytest.mark.parametrize("port", ["wrench", "inertia", "damping"])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_admittance_rejects_non_finite_inputs(port, bad):
    system = admittance()
    context = system.CreateDefaultContext()
    values = {"wrench": np.ones(6), "inertia": M0, "damping": D0}
    values[port] = values[port].copy()
    values[port][3] = bad
    fix(system, context, **values)
    context.SetTime(0.25)
    with pytest.raises(NonFiniteInputError, match=rf"'{port}'.*t = 0\.250000"):
        system.EvalUniquePeriodicDiscreteUpdate(context)


def test_admittance_rejects_non_positive_inertia_and_negative_damping():
    system = admittance()
    context = system.CreateDefaultContext()
    fix(system, context, wrench=np.ones(6), inertia=np.r_[M0[:5], 0.0], damping=D0)
    with pytest.raises(InvalidInputError, match="inertia"):
        system.EvalUniquePeriodicDiscreteUpdate(context)
    fix(system, context, inertia=M0, damping=np.r_[D0[:5], -1.0])
    with pytest.raises(InvalidInputError, match="damping"):
        system.EvalUniquePeriodicDiscreteUpdate(context)


# --- EnergyTank -----------------------------------------------------------------------


def test_tank_first_update_uses_m_minus_1_equal_m0():
    system = tank()
    context = system.CreateDefaultContext()
    assert out(system, context, "energy")[0] == T0
    assert out(system, context, "deficit")[0] == 0.0
    v = np.array([0.1, -0.2, 0.3, 0.4, -0.5, 0.6])
    m0 = M0 * 3.0  # anything: the first m is also m_{−1}, so no inertia change is booked
    d0 = D0 * 2.0
    fix(system, context, velocity=v, inertia=m0, damping=d0)
    tick(system, context)
    T1 = T0 + H * sum(d0[j] * v[j] ** 2 for j in range(6))
    assert out(system, context, "energy")[0] == pytest.approx(T1, rel=1e-12)
    # second tick: the remembered m_0, d_0 are the first inputs
    m1 = m0.copy()
    m1[3] += 0.2
    d1 = D0 * 5.0
    fix(system, context, inertia=m1, damping=d1)
    tick(system, context)
    T2 = T1 + H * sum(d0[j] * v[j] ** 2 for j in range(6)) - 0.5 * 0.2 * v[3] ** 2
    assert out(system, context, "energy")[0] == pytest.approx(T2, rel=1e-12)
    assert out(system, context, "deficit")[0] == 0.0


def test_tank_update_matches_core_step():
    rng = np.random.default_rng(10)
    system = tank()
    context = system.CreateDefaultContext()
    params = core.TankParams(T0, DELTA, TBAR, H)
    state = None
    hit_floor = False
    for _ in range(2000):
        v = rng.uniform(-1, 1, 6)
        m = M0 * rng.uniform(1, 4, 6)
        d = D0 * rng.uniform(1, 4, 6)
        if state is None:  # m_{−1} = m_0: the system takes them from its first inputs
            state = core.tank_initial_state(params, m, d)
        fix(system, context, velocity=v, inertia=m, damping=d)
        tick(system, context)
        state = core.tank_step(params, state, v, m.copy(), d.copy())
        assert out(system, context, "energy")[0] == pytest.approx(state.energy, rel=1e-12)
        assert out(system, context, "deficit")[0] == pytest.approx(state.deficit, rel=1e-12)
        hit_floor |= state.deficit > 0
    assert hit_floor


@pytest.mark.parametrize("port", ["velocity", "inertia", "damping"])
def test_tank_rejects_non_finite_inputs(port):
    system = tank()
    context = system.CreateDefaultContext()
    fix(system, context, velocity=np.ones(6), inertia=M0, damping=D0)
    fix(system, context, **{port: NAN6})
    with pytest.raises(NonFiniteInputError, match=f"'{port}'"):
        system.EvalUniquePeriodicDiscreteUpdate(context)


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
        _fix_all(system, context, np.random.default_rng(0))
        fix(system, context, **{port: NAN6})
        with pytest.raises(NonFiniteInputError, match=f"'{port}'"):
            system.EvalUniquePeriodicDiscreteUpdate(context)


# --- ParameterAdapter -----------------------------------------------------------------


def test_adapter_update_matches_core_step():
    rng = np.random.default_rng(12)
    system = adapter()
    context = system.CreateDefaultContext()
    assert np.array_equal(out(system, context, "inertia"), M0)
    assert np.array_equal(out(system, context, "damping"), D0)
    params = core.AdapterParams(M0, D0, ALPHA, XD, MBAR, 0.99, DELTA, H)
    state = core.adapter_initial_state(params)
    for _ in range(1000):
        flag = float(rng.random() < 0.3)
        T = float(rng.uniform(DELTA, TBAR))
        v = rng.uniform(-1.5, 1.5, 6) * XD
        fix(system, context, detected=flag, tank_energy=T, velocity=v)
        tick(system, context)
        state = core.adapter_step(params, state, flag > 0.5, T, v)
        assert np.allclose(out(system, context, "inertia"), state.inertia, rtol=1e-12, atol=0)
        assert np.allclose(out(system, context, "damping"), state.damping, rtol=1e-12, atol=0)
        assert np.allclose(
            out(system, context, "damping"),
            RD * out(system, context, "inertia"),
            rtol=1e-12,
            atol=0,
        )
    assert np.any(state.inertia > M0)


def test_adapter_first_detection_is_eq22_one_period_later():
    system = adapter()
    context = system.CreateDefaultContext()
    v = 0.5 * XD
    fix(system, context, detected=0.0, tank_energy=1.5, velocity=v)
    for _ in range(10):
        tick(system, context)
        assert np.array_equal(out(system, context, "inertia"), M0)
    fix(system, context, detected=1.0)
    tick(system, context)
    s = [min(2 * ALPHA[j] * (1.5 - DELTA) / XD[j] ** 2, MBAR[j]) for j in range(6)]
    assert np.allclose(out(system, context, "inertia") - M0, s, rtol=1e-9, atol=0)
    assert np.allclose(out(system, context, "damping"), RD * (M0 + s), rtol=1e-12, atol=0)


def test_adapter_disabled_holds_nominal_parameters():
    system = adapter(enabled=False)
    context = system.CreateDefaultContext()
    fix(system, context, detected=1.0, tank_energy=1.5, velocity=np.zeros(6))
    assert system.GetUniquePeriodicDiscreteUpdateAttribute() is None
    assert np.array_equal(out(system, context, "inertia"), M0)
    assert np.array_equal(out(system, context, "damping"), D0)


@pytest.mark.parametrize("port", ["detected", "tank_energy", "velocity"])
def test_adapter_rejects_non_finite_inputs(port):
    system = adapter()
    context = system.CreateDefaultContext()
    fix(system, context, detected=1.0, tank_energy=1.5, velocity=np.zeros(6))
    fix(system, context, **{port: np.full(system.GetInputPort(port).size(), np.nan)})
    with pytest.raises(NonFiniteInputError, match=f"'{port}'"):
        system.EvalUniquePeriodicDiscreteUpdate(context)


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


# --- the four blocks in a Simulator ---------------------------------------------------


class TableSource(LeafSystem):
    """Outputs row ``round(t / h)`` of a table (held after its end): a sampled signal."""

    def __init__(self, rows: np.ndarray, name: str):
        super().__init__()
        self._rows = np.asarray(rows, float)
        self.DeclareVectorOutputPort(name, self._rows.shape[1], self._calc)

    def _calc(self, context, output):
        k = min(int(round(context.get_time() / H)), len(self._rows) - 1)
        output.SetFromVector(self._rows[k])


def build_loop(wrench_rows, meas_v_rows, meas_a_rows, threshold):
    builder = DiagramBuilder()
    adm = builder.AddNamedSystem("admittance", admittance())
    tnk = builder.AddNamedSystem("tank", tank())
    det = builder.AddNamedSystem("detector", detector(threshold=threshold))
    ada = builder.AddNamedSystem("adapter", adapter(forgetting_factor=0.995))
    F = builder.AddSystem(TableSource(wrench_rows, "wrench"))
    mv = builder.AddSystem(TableSource(meas_v_rows, "v"))
    ma = builder.AddSystem(TableSource(meas_a_rows, "a"))
    c = builder.Connect
    c(F.get_output_port(), adm.GetInputPort("wrench"))
    c(ada.GetOutputPort("inertia"), adm.GetInputPort("inertia"))
    c(ada.GetOutputPort("damping"), adm.GetInputPort("damping"))
    c(adm.GetOutputPort("velocity"), tnk.GetInputPort("velocity"))
    c(ada.GetOutputPort("inertia"), tnk.GetInputPort("inertia"))
    c(ada.GetOutputPort("damping"), tnk.GetInputPort("damping"))
    c(adm.GetOutputPort("velocity"), det.GetInputPort("reference_velocity"))
    c(adm.GetOutputPort("acceleration"), det.GetInputPort("reference_acceleration"))
    c(mv.get_output_port(), det.GetInputPort("measured_velocity"))
    c(ma.get_output_port(), det.GetInputPort("measured_acceleration"))
    c(det.GetOutputPort("detected"), ada.GetInputPort("detected"))
    c(tnk.GetOutputPort("energy"), ada.GetInputPort("tank_energy"))
    c(adm.GetOutputPort("velocity"), ada.GetInputPort("velocity"))
    return builder.Build(), adm, tnk, det, ada


def core_loop(wrench_rows, meas_v_rows, meas_a_rows, threshold, n):
    """The loop of docs/design.md §Conventions: at tick i all four blocks update from the values
    held at tick i."""
    pa = core.AdmittanceParams(H)
    pt = core.TankParams(T0, DELTA, TBAR, H)
    pd = core.DetectorParams(threshold, XD, XDD, RD, H)
    pp = core.AdapterParams(M0, D0, ALPHA, XD, MBAR, 0.995, DELTA, H)
    a = core.admittance_initial_state()
    t = core.tank_initial_state(pt, M0, D0)
    p = core.adapter_initial_state(pp)
    psi, det = 0.0, False
    flags = []
    for i in range(n):
        a_next = core.admittance_step(pa, a, wrench_rows[i], p.inertia, p.damping)
        t_next = core.tank_step(pt, t, a.velocity, p.inertia, p.damping)
        psi_next, det_next = core.detection_index(
            pd, a.velocity, a.acceleration, meas_v_rows[i], meas_a_rows[i]
        )
        p_next = core.adapter_step(pp, p, det, t.energy, a.velocity)
        a, t, p, psi, det = a_next, t_next, p_next, psi_next, det_next
        flags.append(det)
    return a, t, p, psi, det, flags


def _signals(n, seed=13):
    rng = np.random.default_rng(seed)
    k = np.arange(n)[:, None]
    F = D0 * XD * np.sin(2 * np.pi * k * H * np.array([1.0, 1.5, 2.0, 2.5, 3.0, 3.5]))
    return F, rng.normal(0, 0.05, (n, 6)), rng.normal(0, 0.5, (n, 6))


def test_diagram_matches_the_core_loop():
    n = 400
    F, mv, ma = _signals(n)
    threshold = 0.9
    diagram, adm, tnk, det, ada = build_loop(F, mv, ma, threshold)
    simulator = Simulator(diagram)
    # updates at t = 0, h, ..., (n−1) h; stop half a period before the next one
    simulator.AdvanceTo((n - 0.5) * H)
    root = simulator.get_context()
    a, t, p, psi, flag, flags = core_loop(F, mv, ma, threshold, n)
    assert 0 < sum(flags) < n  # detections happened, not on every tick
    ca = adm.GetMyContextFromRoot(root)
    assert np.allclose(adm.GetOutputPort("velocity").Eval(ca), a.velocity, rtol=1e-9, atol=1e-15)
    assert adm.GetOutputPort("kinetic_energy").Eval(ca)[0] == pytest.approx(
        a.kinetic_energy, rel=1e-9
    )
    X = adm.GetOutputPort("pose").Eval(ca)
    assert np.allclose(X.translation(), a.p_WE, atol=1e-12)
    assert np.allclose(X.rotation().matrix(), a.R_WE, atol=1e-12)
    ct = tnk.GetMyContextFromRoot(root)
    assert tnk.GetOutputPort("energy").Eval(ct)[0] == pytest.approx(t.energy, rel=1e-9)
    assert tnk.GetOutputPort("deficit").Eval(ct)[0] == 0.0
    cp = ada.GetMyContextFromRoot(root)
    assert np.allclose(ada.GetOutputPort("inertia").Eval(cp), p.inertia, rtol=1e-9, atol=0)
    assert np.any(p.inertia > M0)
    cd = det.GetMyContextFromRoot(root)
    assert det.GetOutputPort("index").Eval(cd)[0] == pytest.approx(psi, rel=1e-9)


def test_non_finite_wrench_stops_the_simulation_naming_port_and_time():
    n, k_bad = 200, 37
    F, mv, ma = _signals(n)
    F = F.copy()
    F[k_bad:, 4] = np.nan  # the sensor fails at t = 37 ms
    diagram, adm, tnk, det, ada = build_loop(F, mv, ma, 0.9)
    simulator = Simulator(diagram)
    with pytest.raises(RuntimeError) as info:
        simulator.AdvanceTo(n * H)
    assert isinstance(info.value, NonFiniteInputError)
    msg = str(info.value)
    assert "'wrench'" in msg
    assert f"{k_bad * H:.6f}" in msg  # t = 0.037000 s
    root = simulator.get_context()
    assert root.get_time() == pytest.approx(k_bad * H, abs=1e-12)
    ca = adm.GetMyContextFromRoot(root)
    for name in ("velocity", "acceleration", "kinetic_energy"):
        assert np.all(np.isfinite(adm.GetOutputPort(name).Eval(ca)))
    assert np.all(np.isfinite(adm.GetOutputPort("pose").Eval(ca).GetAsMatrix4()))
    # the last finite state is held: the state after the k_bad updates at t < t_bad
    a, t, p, *_ = core_loop(F, mv, ma, 0.9, k_bad)
    assert np.allclose(adm.GetOutputPort("velocity").Eval(ca), a.velocity, rtol=1e-9, atol=1e-15)
    assert tnk.GetOutputPort("energy").Eval(tnk.GetMyContextFromRoot(root))[0] == pytest.approx(
        t.energy, rel=1e-9
    )


def test_abstract_pose_port_allocates_a_rigid_transform():
    system = admittance()
    value = system.GetOutputPort("pose").Allocate()
    assert isinstance(value, AbstractValue)
    assert isinstance(value.get_value(), RigidTransform)
