"""The four controller blocks in a small Diagram and a ``Simulator``, against a Python loop
of the core steps (docs/design.md §Conventions: at tick i every block updates from the
values held at tick i); and a clean stop on a non-finite wrench.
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
    T0,
    TBAR,
    XD,
    XDD,
    H,
    adapter,
    admittance,
    detector,
    tank,
)
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem

from drake_admittance import core
from drake_admittance.systems import NonFiniteInputError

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
