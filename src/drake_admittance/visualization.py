"""Seeing a run: a Meshcat view of the closed loop, live and/or as a self-contained HTML replay.

:func:`run_with_meshcat` builds the loop with Drake's ``MeshcatVisualizer`` (the LWR 4+ and
its handle, from the plant's SceneGraph), runs it like
:func:`drake_admittance.simulation.run_scenario` and, every :data:`OVERLAY_PERIOD` of
simulated time, updates an overlay under :data:`PREFIX`:

- ``force``: an arrow from E along the human's force ``f_E_W`` [N] (the true force, before
  the sensor), :data:`ARROW_M_PER_N` long per newton;
- ``hand``: a sphere at the hand's intended position ``p_WH`` [m];
- ``detected``: a red halo around E while the detector flags an oscillation;
- ``gauges/tank``: a green bar, full at the tank's ``T̄`` (``controller.max_energy``), with a
  red line at ``δ`` (``controller.min_energy``);
- ``gauges/inertia``: a blue bar for the first active DOF's ``m`` [kg],
  ``log(m/m(0)) / log(INERTIA_FULL_SCALE)`` high (empty at the nominal inertia, full at
  :data:`INERTIA_FULL_SCALE` × ``m(0)``).

Everything is moved by ``SetTransform``/``SetProperty`` with the simulated time, so the
recording (Meshcat's animation) replays the overlay with the arm. With a live view the two
gauge values are also shown as numbers in Meshcat's control panel (sliders, live only: a
static page has no controls).
"""

import logging
import math
import sys
import time

import numpy as np
from pydrake.geometry import (
    Box,
    Cylinder,
    Meshcat,
    MeshcatCone,
    MeshcatParams,
    MeshcatVisualizer,
    Rgba,
    Sphere,
)
from pydrake.math import RigidTransform, RotationMatrix

from drake_admittance import robot
from drake_admittance.scenario import Scenario, first_active_dof
from drake_admittance.simulation import RunResult, run_scenario

logger = logging.getLogger(__name__)

#: Meshcat path under which the overlay lives.
PREFIX = "/admittance"
#: Simulated time between overlay updates [s] (two frames of the 64 fps recording).
OVERLAY_PERIOD = 1.0 / 32.0
#: Force arrow length per newton [m/N].
ARROW_M_PER_N = 0.05
#: Longest force arrow drawn [m] (longer ones are clipped to this).
ARROW_MAX_LENGTH = 0.5
#: Forces below this are not drawn [N].
ARROW_MIN_FORCE = 0.02
#: Inertia ratio ``m/m(0)`` at which the inertia gauge is full [-].
INERTIA_FULL_SCALE = 20.0
#: Height of a full gauge [m].
GAUGE_HEIGHT = 0.35
#: Where the gauges stand, in W [m] (beside the arm, facing the default camera).
GAUGE_ORIGIN = np.array([0.25, -0.45, 0.0])
#: Default camera and its target, in W [m].
CAMERA_POSE = (np.array([1.05, -0.95, 0.7]), np.array([0.3, -0.1, 0.3]))

_TANK_SLIDER = "tank energy T [J]"
_INERTIA_SLIDER = "inertia m [kg]"


def gauge_levels(T: float, m: float, T_max: float, m0: float) -> tuple[float, float]:
    """Fill fractions in [0, 1] of the tank gauge (``T / T̄``, ``T`` and ``T̄`` [J]) and of
    the inertia gauge (``log(m/m(0)) / log(INERTIA_FULL_SCALE)``, ``m`` and ``m(0)`` [kg]),
    clipped to [0, 1]."""
    tank = T / T_max
    inertia = math.log(max(m, 1e-300) / m0) / math.log(INERTIA_FULL_SCALE)
    return min(max(tank, 0.0), 1.0), min(max(inertia, 0.0), 1.0)


def _rotation_z_to(u: np.ndarray) -> RotationMatrix:
    """A rotation whose z axis is the unit vector ``u``."""
    z = u / np.linalg.norm(u)
    a = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(a, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return RotationMatrix(np.column_stack([x, y, z]))


class AdmittanceOverlay:
    """The overlay of the module docstring in ``meshcat``, updated from a loop's context.

    Args:
        meshcat: where to draw.
        loop: the :class:`drake_admittance.diagram.AdmittanceLoop` being simulated.
        sliders: also show tank energy and inertia as (read-only) sliders in the control
            panel (live views only).
    """

    def __init__(self, meshcat: Meshcat, loop, *, sliders: bool = False):
        self._meshcat = meshcat
        self._loop = loop
        c = loop.scenario.controller
        self._j = first_active_dof(c.active_dofs)
        self._m0 = float(c.nominal_inertia[self._j])
        self._T_max = float(c.max_energy)
        self._E = loop.plant.GetFrameByName(robot.EE_FRAME_NAME)
        self._sliders = sliders
        self._direction = RotationMatrix()
        self._create()

    def _create(self) -> None:
        mc, p = self._meshcat, PREFIX
        mc.Delete(p)
        # force arrow: a unit-length shaft (scaled along z to the force) and a cone head
        magenta = Rgba(0.85, 0.1, 0.75, 1.0)
        mc.SetObject(f"{p}/force/shaft/body", Cylinder(0.006, 1.0), magenta)
        mc.SetTransform(f"{p}/force/shaft/body", RigidTransform([0.0, 0.0, 0.5]))
        # the cone's apex is at its origin and it opens along +z: flip it to point along +z
        mc.SetObject(f"{p}/force/head/body", MeshcatCone(0.04, 0.016, 0.016), magenta)
        mc.SetTransform(
            f"{p}/force/head/body",
            RigidTransform(RotationMatrix.MakeXRotation(math.pi), [0.0, 0.0, 0.0]),
        )
        mc.SetObject(f"{p}/hand", Sphere(0.018), Rgba(0.95, 0.8, 0.1, 0.9))
        mc.SetObject(f"{p}/detected", Sphere(0.06), Rgba(1.0, 0.0, 0.0, 0.3))
        # gauges: a translucent case, a bar scaled along z from the floor up
        for k, (name, rgba) in enumerate(
            [("tank", Rgba(0.1, 0.75, 0.2, 1.0)), ("inertia", Rgba(0.15, 0.35, 0.95, 1.0))]
        ):
            g = f"{p}/gauges/{name}"
            mc.SetTransform(g, RigidTransform(GAUGE_ORIGIN + [0.0, 0.09 * k, 0.0]))
            mc.SetObject(f"{g}/case", Box(0.05, 0.05, GAUGE_HEIGHT), Rgba(0.5, 0.5, 0.5, 0.25))
            mc.SetTransform(f"{g}/case", RigidTransform([0.0, 0.0, GAUGE_HEIGHT / 2]))
            mc.SetObject(f"{g}/bar/body", Box(0.04, 0.04, GAUGE_HEIGHT), rgba)
            mc.SetTransform(f"{g}/bar/body", RigidTransform([0.0, 0.0, GAUGE_HEIGHT / 2]))
        c = self._loop.scenario.controller
        mc.SetObject(f"{p}/gauges/tank/min", Box(0.06, 0.06, 0.003), Rgba(0.9, 0.1, 0.1, 1.0))
        mc.SetTransform(
            f"{p}/gauges/tank/min",
            RigidTransform([0.0, 0.0, GAUGE_HEIGHT * c.min_energy / self._T_max]),
        )
        if self._sliders:
            mc.AddSlider(_TANK_SLIDER, 0.0, self._T_max, 1e-3, float(c.initial_energy))
            mc.AddSlider(_INERTIA_SLIDER, 0.0, INERTIA_FULL_SCALE * self._m0, 1e-3, self._m0)

    def update(self, context) -> None:
        """Draw the overlay for the loop's root ``context`` at its time (recorded at that
        time if the Meshcat is recording)."""
        loop, mc, p = self._loop, self._meshcat, PREFIX
        t = context.get_time()
        X_WE = self._E.CalcPoseInWorld(loop.plant.GetMyContextFromRoot(context))
        human_ctx = loop.human.GetMyContextFromRoot(context)
        f_E_W = np.array(loop.human.get_wrench_output_port().Eval(human_ctx))[3:]
        X_WH = loop.human.GetOutputPort("hand_pose").Eval(human_ctx)
        T = _eval(loop.tank, loop.tank.get_energy_output_port(), context)[0]
        m = _eval(loop.adapter, loop.adapter.get_inertia_output_port(), context)[self._j]
        detected = _eval(loop.detector, loop.detector.get_detected_output_port(), context)[0] > 0.5

        f = float(np.linalg.norm(f_E_W))
        if f >= ARROW_MIN_FORCE:
            self._direction = _rotation_z_to(f_E_W)
        length = min(f * ARROW_M_PER_N, ARROW_MAX_LENGTH) if f >= ARROW_MIN_FORCE else 1e-4
        mc.SetTransform(f"{p}/force", RigidTransform(self._direction, X_WE.translation()), t)
        mc.SetProperty(f"{p}/force/shaft", "scale", [1.0, 1.0, length], t)
        mc.SetTransform(f"{p}/force/head", RigidTransform([0.0, 0.0, length + 0.04]), t)
        mc.SetProperty(f"{p}/force", "visible", f >= ARROW_MIN_FORCE, t)
        mc.SetTransform(f"{p}/hand", RigidTransform(X_WH.translation()), t)
        mc.SetTransform(f"{p}/detected", RigidTransform(X_WE.translation()), t)
        mc.SetProperty(f"{p}/detected", "visible", bool(detected), t)
        tank, inertia = gauge_levels(T, m, self._T_max, self._m0)
        for name, level in (("tank", tank), ("inertia", inertia)):
            # a zero scale makes three.js' matrix singular: keep a sliver
            mc.SetProperty(f"{p}/gauges/{name}/bar", "scale", [1.0, 1.0, max(level, 1e-3)], t)
        if self._sliders:
            mc.SetSliderValue(_TANK_SLIDER, T)
            mc.SetSliderValue(_INERTIA_SLIDER, m)


def _eval(system, port, root_context) -> np.ndarray:
    return np.asarray(port.Eval(system.GetMyContextFromRoot(root_context)), dtype=float)


def _find_visualizer(diagram) -> MeshcatVisualizer:
    found = [s for s in diagram.GetSystems() if isinstance(s, MeshcatVisualizer)]
    if len(found) != 1:
        raise RuntimeError(f"expected one MeshcatVisualizer in the diagram, found {len(found)}")
    return found[0]


def run_with_meshcat(
    scenario: Scenario,
    *,
    live: bool,
    html: str | None,
    progress: bool,
    meshcat: Meshcat | None = None,
) -> RunResult:
    """Run ``scenario`` with a Meshcat view; returns the same :class:`RunResult` as
    :func:`drake_admittance.simulation.run_scenario`.

    Args:
        scenario: what to run.
        live: print the view's URL before the run, run no faster than real time and, if
            stdin is a terminal, keep serving the view after the run until Enter or Ctrl-C.
        html: if given, record the run and write Meshcat's self-contained static HTML
            replay (the scene plus the animation; no network needed to open it) to this path.
        progress: tqdm progress bar.
        meshcat: use this Meshcat instead of a new one on ``localhost``.
    """
    from drake_admittance.diagram import MakeAdmittanceDiagram

    if meshcat is None:
        meshcat = Meshcat(MeshcatParams(host="localhost"))
    meshcat.SetCameraPose(*CAMERA_POSE)
    if live:
        print(f"Meshcat: {meshcat.web_url()}", flush=True)
    loop = MakeAdmittanceDiagram(scenario, meshcat=meshcat)
    visualizer = _find_visualizer(loop.diagram)
    overlay = AdmittanceOverlay(meshcat, loop, sliders=live)
    # Record in both modes: a live view gets the animation (replay, scrub) after the run.
    visualizer.DeleteRecording()
    visualizer.StartRecording(set_transforms_while_recording=True)
    on_chunk = overlay.update
    if live:
        # a live view runs no faster than real time (it may be slower: the machine decides)
        wall0 = [None]

        def on_chunk(context):
            overlay.update(context)
            t = context.get_time()
            meshcat.SetSimulationTime(t)
            if wall0[0] is None:
                wall0[0] = time.perf_counter() - t
            ahead = t - (time.perf_counter() - wall0[0])
            if ahead > 0:
                time.sleep(ahead)

    result = run_scenario(
        scenario, progress=progress, loop=loop, chunk=OVERLAY_PERIOD, on_chunk=on_chunk
    )
    visualizer.StopRecording()
    visualizer.PublishRecording()
    if html is not None:
        import pathlib

        path = pathlib.Path(html)
        if path.parent != pathlib.Path(""):
            path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(meshcat.StaticHtml(), encoding="utf-8")
        logger.info("wrote the Meshcat replay %s", path)
        if progress:
            print(f"wrote the Meshcat replay {path}", flush=True)
    if live and sys.stdin is not None and sys.stdin.isatty():
        print(
            f"Meshcat: {meshcat.web_url()} (the run replays from its Animations panel); "
            "press Enter or Ctrl-C to quit",
            flush=True,
        )
        try:
            sys.stdin.readline()
        except KeyboardInterrupt:
            pass
    return result
