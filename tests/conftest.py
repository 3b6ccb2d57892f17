"""Shared test helpers: the device-under-test steps and the controller-block factories.

Device under test (Drake's style): a default context, ``fix`` the inputs, ``tick`` one
``EvalUniquePeriodicDiscreteUpdate`` written back into the context, read outputs with ``out``.
The factories build each controller LeafSystem with the constants below (any argument can be
overridden by keyword). Test modules import them: ``from conftest import fix, tick, out``.
"""

from __future__ import annotations

import functools
import os

import numpy as np
import pytest

from drake_admittance.systems import (
    AdmittanceModel,
    EnergyTank,
    OscillationDetector,
    ParameterAdapter,
)

H = 1e-3  # s, control period of the device-under-test helpers
M0 = np.array([0.05, 0.06, 0.07, 0.5, 0.8, 1.2])  # kg·m², kg
D0 = np.array([0.4, 0.5, 0.6, 5.0, 7.0, 9.0])  # N·m·s/rad, N·s/m
RD = D0 / M0  # 1/s
ALPHA = [0.02, 0.03, 0.05, 0.5, 0.2, 0.2]  # -, weights summing to 1
XD = np.array([1.0, 1.2, 1.4, 0.5, 0.6, 0.7])  # rad/s, m/s
XDD = np.array([10.0, 12.0, 14.0, 5.0, 6.0, 7.0])  # rad/s², m/s²
MBAR = [1.0, 1.0, 1.0, 5.0, 5.0, 5.0]  # kg·m², kg per period
T0, DELTA, TBAR = 1.0, 0.1, 2.0  # J
NAN6 = np.full(6, np.nan)


# --- device under test -------------------------------------------------------------------


def fix(system, context, **values):
    """``FixValue`` each named input port (scalars become 1-vectors)."""
    for name, value in values.items():
        system.GetInputPort(name).FixValue(context, np.atleast_1d(np.asarray(value, float)))


#: The optional inputs that hold a block while a protective stop holds the arm: unconnected
#: means running (docs/safety.md, section 3).
HOLD_INPUTS = ("stopped", "measured_pose")


def fix_random(system, context, rng):
    """Fix every input port but the optional :data:`HOLD_INPUTS` (left unconnected: running)
    to uniform values in [0.5, 1.5)."""
    for i in range(system.num_input_ports()):
        port = system.get_input_port(i)
        if port.get_name() not in HOLD_INPUTS:
            port.FixValue(context, rng.uniform(0.5, 1.5, port.size()))


def tick(system, context, period: float = H):
    """One periodic update, written back into ``context``; time advances by ``period`` s."""
    context.SetDiscreteState(system.EvalUniquePeriodicDiscreteUpdate(context))
    context.SetTime(context.get_time() + period)


def out(system, context, name):
    """The named output port's value (an array, or the abstract value)."""
    return system.GetOutputPort(name).Eval(context)


def out1(system, context, name) -> float:
    """A one-element output port's value as a float."""
    return float(system.GetOutputPort(name).Eval(context)[0])


# --- parameter factories -----------------------------------------------------------------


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


def adapter_args(**kw) -> dict:
    """Keyword arguments of ``ParameterAdapter`` / ``core.AdapterParams`` (overridable)."""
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
    return {**args, **kw}


def adapter(**kw):
    return ParameterAdapter(**adapter_args(**kw))


# --- shared closed-loop runs -------------------------------------------------------------

#: Length [s] of each shipped scenario's short whole-loop run, shared by test_closed_loop
#: (passivity at every tick), test_passivity_monitor (the logged energy arrays) and
#: test_core_controller (the core object replays the log): 2.5 s covers the first
#: stiffening where there is one; fig2 and fig2_robust run 3 s (the stiff hold begins at
#: 2.3 s, the adapter draws at 2.31 s: the first episode's detections and inertia rise; 3 s
#: of fig2 is also the stored reference run), sensor-faults its whole 4 s (all four faults).
SHORT_RUN = {"fig2": 3.0, "fig2_robust": 3.0, "sensor-faults": 4.0}
DEFAULT_SHORT_RUN = 2.5


@functools.cache
def benchmark_module(name: str):
    """``benchmarks/NAME.py`` imported as a module (the benchmarks are scripts, not a
    package), once per test session."""
    import importlib.util
    import pathlib

    path = pathlib.Path(__file__).resolve().parents[1] / "benchmarks" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def scenario_run(name: str, duration: float | None = None, adaptation: bool | None = None):
    """The shipped scenario ``name`` (cut to ``duration`` s and with ``controller.adaptation``
    set when given), simulated once per test session and shared by every test that needs
    that very run. Its arrays are read-only; treat its metrics and scenario as such too."""
    from drake_admittance.scenario import load_scenario

    s = load_scenario(name)
    d = s.duration if duration is None else float(duration)
    a = s.controller.adaptation if adaptation is None else bool(adaptation)
    return _scenario_run(name, d, a)


def short_run(name: str, adaptation: bool):
    """``name``'s short shared run (:data:`SHORT_RUN`), with or without adaptation."""
    return scenario_run(name, SHORT_RUN.get(name, DEFAULT_SHORT_RUN), adaptation)


def fig2_run(duration: float, adaptation: bool = True):
    """The shipped ``fig2`` cut to ``duration`` s (:func:`scenario_run`)."""
    return scenario_run("fig2", duration, adaptation)


def lcm_controller_sim(scenario):
    """The LCM controller of ``scenario`` (``MakeAdmittanceController`` on ``memq://``, no
    LCM interface system) in its own Simulator, its context initialized:
    ``(sim, core, ctx)``, ``core`` the fused controller system and ``ctx`` its context."""
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.analysis import Simulator

    from drake_admittance.hardware.controller_diagram import MakeAdmittanceController

    ctl = MakeAdmittanceController(scenario, DrakeLcm("memq://"), lcm_interface=False)
    sim = Simulator(ctl.diagram)
    ctl.initialize_context(sim.get_mutable_context())
    core = ctl.admittance
    return sim, core, core.GetMyContextFromRoot(sim.get_context())


@functools.cache
def _scenario_run(name: str, duration: float, adaptation: bool):
    from drake_admittance.scenario import load_scenario, with_overrides
    from drake_admittance.simulation import run_scenario

    s = with_overrides(
        load_scenario(name), duration=duration, **{"controller.adaptation": adaptation}
    )
    r = run_scenario(s, progress=False)
    for v in r.arrays.values():
        if isinstance(v, np.ndarray):
            v.flags.writeable = False  # shared: a test that writes into it fails loudly
    return r


# --- every closed-loop test is marked slow -----------------------------------------------

_running = {"item": None}


def pytest_runtest_setup(item):
    _running["item"] = item


def pytest_runtest_teardown(item):
    _running["item"] = None


def pytest_configure(config):
    """Make building the whole closed loop (robot plant + position loop, what
    ``MakeAdmittanceDiagram`` and every run of a scenario do) fail in a test, or a fixture
    it uses, that is not marked ``@pytest.mark.slow``: ``pytest -m "not slow"`` stays fast."""
    from drake_admittance import diagram

    original = diagram.AddLwr4PlusWithPositionControl

    @functools.wraps(original)
    def guarded(*args, **kwargs):
        item = _running["item"]
        if item is not None and item.get_closest_marker("slow") is None:
            raise AssertionError(f"{item.nodeid} builds the closed loop: mark it @pytest.mark.slow")
        return original(*args, **kwargs)

    diagram.AddLwr4PlusWithPositionControl = guarded


# --- both cores for the whole suite (pytest-xdist, the dev extra) --------------------------

#: Test modules that share a simulation through :func:`scenario_run` (or time something and
#: so should not run beside another module that does): each set runs in one xdist group, on
#: one worker, so no shared run is computed twice and no two timed tests overlap. Every
#: other module is a group of its own (its module-scoped fixtures are computed once).
SHARED_GROUPS = {
    "short_runs": (
        "test_closed_loop.py",  # every shipped scenario's short run, fixed and adaptive
        "test_core_controller.py",
        "test_passivity_monitor.py",
        "test_energy.py",
        "test_reference_log.py",
        "test_sensor_faults.py",  # sensor-faults' whole 4 s = its short run
    ),
    "fig2_12s": ("test_hardware.py", "test_metrics.py"),  # fig2's whole run (hardware: timers)
    "calibration": ("test_calibration.py", "test_user_scenario.py"),  # the 62 s calibration run
    "fig2_1_5s": ("test_ik.py", "test_logs.py"),
    "timed": ("test_bench.py", "test_tuning.py"),  # wall-clock ratios measured in one run
    "teach_shipped": ("test_teach_shipped.py",),  # two whole 13 s lessons, then their replays
}
_GROUP_OF = {module: group for group, modules in SHARED_GROUPS.items() for module in modules}
#: Groups handed out first (the longest: ≈ 40–75 s each serially), so that neither worker is
#: left with a long group at the end while the other idles.
FIRST = ("calibration", "short_runs", "fig2_12s", "teach_shipped")


def _is_worker(config) -> bool:
    return hasattr(config, "workerinput") or "PYTEST_XDIST_WORKER" in os.environ


@pytest.hookimpl(tryfirst=True)
def pytest_cmdline_main(config):
    """``python -m pytest`` with no paths (the whole suite, or ``-m "not slow"``) runs on
    ``-n auto`` workers with ``--dist loadgroup`` when pytest-xdist is installed; naming files
    or tests, ``-n``/``--dist``, ``-p no:xdist`` or ``--pdb`` keeps pytest's own choice."""
    if _is_worker(config):  # a worker never starts workers of its own
        if getattr(config, "workerinput", {}).get("drake_admittance_loadgroup"):
            config.option.loadgroup = True  # send the groups, as with --dist loadgroup
        return
    if not config.pluginmanager.hasplugin("xdist") or config.getoption("usepdb", False):
        return
    if config.args_source != pytest.Config.ArgsSource.TESTPATHS:
        return
    o = config.option
    if o.numprocesses is None and o.dist == "no" and not o.tx and not o.distload:
        o.numprocesses, o.dist, o.loadscopereorder = "auto", "loadgroup", False


@pytest.hookimpl(optionalhook=True)
def pytest_configure_node(node):
    """Tell the workers that the controller chose ``--dist loadgroup`` itself."""
    node.workerinput["drake_admittance_loadgroup"] = node.config.option.dist == "loadgroup"


def pytest_collection_modifyitems(config, items):
    """On xdist workers: mark each test with its group (:data:`SHARED_GROUPS`, else its
    module) and put the :data:`FIRST` groups first. A serial run is left as it is."""
    if not _is_worker(config):
        return
    for item in items:
        module = item.path.name
        item.add_marker(pytest.mark.xdist_group(_GROUP_OF.get(module, module)))
    rank = {g: i for i, g in enumerate(FIRST)}
    items.sort(key=lambda it: rank.get(_GROUP_OF.get(it.path.name), len(FIRST)))
