"""Walk-through programming, the replay half: the robot does the taught path alone.

:func:`plan_replay` turns a :class:`~drake_admittance.teach.TaughtPath`'s keyframes into
joint positions by inverse kinematics on the LWR 4+ model (Drake's ``InverseKinematics``,
each keyframe's pose to 1 µm and 1e-5 rad, the taught joints as its seed and nominal
posture), joins them into the joint path :func:`drake_admittance.teach.joint_path` (the one
the keyframes were chosen on), cuts it at the dwells, and times each piece with Drake's
``Toppra`` (time-optimal, from rest to rest) within :class:`ReplayLimits`. The timed joint
reference, one sample per control tick, drives :func:`MakeReplayDiagram`: the same plant and
inverse-dynamics position loop as ``simulate`` (``robot`` section of the teaching scenario,
reference low-pass, command delay, protective stop), the admittance off and no hand.
:func:`replay_metrics` measures the run from its log: the replayed end effector against
the taught path (:func:`drake_admittance.core.taught_path.distance_to_path`), the joint
velocities against their limits, the time to arrive against Toppra's.

Units: s, m, rad.
"""

from __future__ import annotations

import dataclasses
import logging
import math

import numpy as np

from drake_admittance import robot
from drake_admittance.core.taught_path import arc_length, distance_to_path, rotation_angles
from drake_admittance.teach import MIN_KNOT_SPACING, TaughtPath, ee_poses, joint_path, knots

logger = logging.getLogger(__name__)

#: s after Toppra's last sample that the replay keeps running (the arm settles; logged)
SETTLE_TIME = 1.0
#: IK tolerances: position [m] and orientation [rad] of a keyframe
IK_POSITION_TOLERANCE = 1e-6
IK_ANGLE_TOLERANCE = 1e-5
#: rad: a measured start farther than this from the path's first keyframe gets an approach
APPROACH_MIN = 1e-4
#: s the arm holds the path's start after an approach move, so that it starts at rest
APPROACH_HOLD = 0.5
#: m/s: E slower than this has come to rest (the arrival of ``duration_s``)
ARRIVAL_SPEED = 1e-3


@dataclasses.dataclass(frozen=True)
class ReplayLimits:
    """What the replay's timing may not exceed.

    The URDF has joint velocity limits but no acceleration limits; the replay uses
    ``q̈_max,i = q̇_max,i / acceleration_time`` (0.5 s from rest to full speed: 3.8–7.1
    rad/s²). At that acceleration the inverse-dynamics loop's tracking error
    ``q̈ / kp`` is at most 0.2 mrad (kp = (2π 30 Hz)²) and the torque it takes stays far
    inside the effort limits.
    """

    max_speed: float = 0.25
    # ^ m/s, E's translational speed (250 mm/s: the reduced speed of ISO 10218-1 for
    # robots moving under an operator's eyes)
    max_angular_speed: float = 1.0  # rad/s, each component of E's angular velocity in W
    velocity_fraction: float = 0.9
    # ^ -, of the URDF joint velocity limits (the protective stop trips at 0.95 of them)
    acceleration_time: float = 0.5  # s, from rest to a joint's velocity limit (see above)

    def __post_init__(self):
        for name, flag in (("max_speed", "--max-speed"),
                           ("max_angular_speed", "--max-angular-speed"),
                           ("velocity_fraction", "--velocity-fraction"),
                           ("acceleration_time", "--acceleration-time")):  # fmt: skip
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise ValueError(f"{flag}: must be > 0, got {v!r}")
        if self.velocity_fraction > 1:
            raise ValueError(f"--velocity-fraction: must be ≤ 1, got {self.velocity_fraction}")

    @property
    def joint_velocity(self) -> np.ndarray:
        """rad/s (7,): the velocity limits Toppra keeps."""
        return self.velocity_fraction * robot.QDOT_LIMIT_RAD_S

    @property
    def joint_acceleration(self) -> np.ndarray:
        """rad/s² (7,): the acceleration limits Toppra keeps."""
        return robot.QDOT_LIMIT_RAD_S / self.acceleration_time


@dataclasses.dataclass
class ReplayPlan:
    """A timed replay: ``t`` (N,) [s] and ``q`` (N, 7) [rad] the joint reference at every
    tick (``h`` apart, the last :data:`SETTLE_TIME` holding the end); ``keyframe_q`` (K, 7)
    [rad] the IK's keyframe joints; ``segments``: per dwell-to-dwell piece (and the approach
    move first, if any) ``(start [s], duration [s], path q(s), s(t))``; ``toppra_duration``
    [s] the sum of the path's pieces (not the approach's)."""

    t: np.ndarray
    q: np.ndarray
    keyframe_q: np.ndarray
    segments: list
    toppra_duration: float
    limits: ReplayLimits
    h: float
    start: float = 0.0  # s, when the path begins (after the approach move, if any)


def keyframe_joints(plant, p_keys, R_keys, q_seeds) -> np.ndarray:
    """Joint positions (K, 7) [rad] that put E at each keyframe pose ``(p_keys (K, 3) [m],
    R_keys (K, 3, 3))``, within the joint limits: Drake's ``InverseKinematics`` on ``plant``,
    the nearest solution to the seed ``q_seeds[k]`` (else to the previous keyframe's
    solution, else to the home posture). Raises ``ValueError`` naming the keyframe that no
    joint positions reach."""
    from pydrake.math import RotationMatrix
    from pydrake.multibody.inverse_kinematics import InverseKinematics
    from pydrake.solvers import Solve

    E = plant.GetFrameByName(robot.EE_FRAME_NAME)
    W = plant.world_frame()
    out = []
    for k, (p, R) in enumerate(zip(p_keys, R_keys, strict=True)):
        seeds = [q_seeds[k]] + ([out[-1]] if out else []) + [robot.Q_HOME]
        q = None
        for seed in seeds:
            ik = InverseKinematics(plant)
            tol = IK_POSITION_TOLERANCE
            ik.AddPositionConstraint(E, np.zeros(3), W, p - tol, p + tol)
            ik.AddOrientationConstraint(W, RotationMatrix(R), E, RotationMatrix(),
                                        IK_ANGLE_TOLERANCE)  # fmt: skip
            prog = ik.get_mutable_prog()
            prog.AddQuadraticErrorCost(np.eye(7), seed, ik.q())
            prog.SetInitialGuess(ik.q(), seed)
            result = Solve(prog)
            if result.is_success():
                q = result.GetSolution(ik.q())
                break
        if q is None:
            raise ValueError(
                f"keyframe_p_WE[{k}]: unreachable: no joint positions within the limits put E "
                f"at p = {np.round(p, 4).tolist()} m with the keyframe's orientation"
            )
        out.append(q)
    return np.array(out)


def _segment_bounds(path: TaughtPath) -> list[tuple[int, int]]:
    """Keyframe index ranges ``(a, b)`` (inclusive) of the dwell-to-dwell pieces."""
    dwell = np.flatnonzero(path.keyframe_dwell)
    ends = sorted({0, len(path.keyframe_index) - 1, *dwell.tolist()})
    return list(zip(ends[:-1], ends[1:], strict=True))


def time_segment(control_plant, q_keys, limits: ReplayLimits):
    """Toppra on the joint path through ``q_keys`` (K ≥ 2, 7) [rad], from rest to rest,
    within ``limits`` (joint velocity and acceleration, E's translational speed and angular
    velocity). Returns ``(path q(s), s(t), duration [s])``; raises ``ValueError`` when
    Toppra finds no timing."""
    from pydrake.multibody.optimization import CalcGridPointsOptions, Toppra

    path = joint_path(q_keys)
    options = CalcGridPointsOptions()
    options.max_seg_length = 0.01  # rad of joint travel: every 0.6° (≈ 5 mm at E)
    options.min_points = 200
    grid = Toppra.CalcGridPoints(path, options)
    toppra = Toppra(path, control_plant, grid)
    v, a = limits.joint_velocity, limits.joint_acceleration
    toppra.AddJointVelocityLimit(-v, v)
    toppra.AddJointAccelerationLimit(-a, a)
    E = control_plant.GetFrameByName(robot.EE_FRAME_NAME)
    toppra.AddFrameTranslationalSpeedLimit(E, limits.max_speed)
    w = limits.max_angular_speed
    big = 1e3  # m/s: the translational part is bounded by the speed limit above
    toppra.AddFrameVelocityLimit(E, np.array([-w, -w, -w, -big, -big, -big]),
                                 np.array([w, w, w, big, big, big]))  # fmt: skip
    s_of_t = toppra.SolvePathParameterization()
    if s_of_t is None:
        raise ValueError("limits: Toppra found no timing of the path within them")
    return path, s_of_t, float(s_of_t.end_time() - s_of_t.start_time())


def plan_replay(path: TaughtPath, limits: ReplayLimits | None = None, h: float = 1e-3,
                settle: float = SETTLE_TIME, start_q=None) -> ReplayPlan:  # fmt: skip
    """The timed replay of ``path`` (module docstring), sampled every ``h`` [s]. With
    ``start_q`` [rad] (the arm's measured joints) farther than :data:`APPROACH_MIN` from the
    path's start, it begins with a straight joint move there, timed within the same limits,
    and :data:`APPROACH_HOLD` at rest (``plan.start`` [s] is when the path itself begins)."""
    limits = ReplayLimits() if limits is None else limits
    plant = robot.MakeLwr4PlusPlant(0.0)
    q_keys = keyframe_joints(plant, path.keyframe_p_WE, path.keyframe_R_WE, path.keyframe_q)
    segments, start = [], 0.0
    if start_q is not None and np.linalg.norm(np.asarray(start_q) - q_keys[0]) > APPROACH_MIN:
        seg_path, s_of_t, duration = time_segment(plant, np.vstack([start_q, q_keys[0]]), limits)
        segments.append((0.0, duration, seg_path, s_of_t))
        start = duration + APPROACH_HOLD
    approach = start
    for a, b in _segment_bounds(path):
        qk = _merge_repeats(q_keys[a : b + 1])
        if len(qk) < 2:  # a dwell that did not move: nothing to time
            continue
        seg_path, s_of_t, duration = time_segment(plant, qk, limits)
        segments.append((start, duration, seg_path, s_of_t))
        start += duration
    n = int(math.ceil((start + settle) / h - 1e-9)) + 1
    t = h * np.arange(n)
    q = np.full((n, q_keys.shape[1]), np.nan)
    ends = {}  # the tick after each piece → the piece's end (Toppra's s(T) falls short by ~1e-6)
    for t0, duration, seg_path, s_of_t in segments:
        inside = np.flatnonzero((t >= t0) & (t < t0 + duration))
        s = s_of_t.vector_values((t[inside] - t0 + s_of_t.start_time()).tolist())[0]
        s = np.clip(s, seg_path.start_time(), seg_path.end_time())
        q[inside] = seg_path.vector_values(s.tolist()).T
        ends[int(inside[-1]) + 1 if inside.size else int(np.searchsorted(t, t0))] = (
            seg_path.value(seg_path.end_time()).ravel()
        )
    held = q_keys[0] if start_q is None else np.asarray(start_q, dtype=float)
    for i in range(n):  # between the pieces and after them: hold where the last one ended
        held = ends.get(i, held)
        if np.isnan(q[i, 0]):
            q[i] = held
    return ReplayPlan(t, q, q_keys, segments, start - approach, limits, h, approach)


def _merge_repeats(q_keys: np.ndarray) -> np.ndarray:
    """``q_keys`` without a keyframe that repeats the previous one's joints."""
    s = knots(q_keys)
    keep = np.concatenate([[True], np.diff(s) >= MIN_KNOT_SPACING])
    return q_keys[keep]


def replay_scenario(scenario, q0, duration: float):
    """The teaching ``scenario`` for the replay: its robot started at ``q0`` [rad], run for
    ``duration`` [s], with no hand (no stiffness, damping, mass or inertia at E, so the
    position loop's model carries no payload either)."""
    from drake_admittance.scenario import SIX_ZERO, HumanParams, with_overrides

    human = HumanParams(
        relaxed_stiffness=list(SIX_ZERO), stiff_stiffness=list(SIX_ZERO),
        relaxed_damping=list(SIX_ZERO), stiff_damping=list(SIX_ZERO),
        hand_mass=0.0, hand_inertia=[0.0, 0.0, 0.0],
    )  # fmt: skip
    return with_overrides(scenario, human=human, duration=float(duration), **{
        "robot.initial_positions": [float(x) for x in q0],
        "robot.payload_mass": None, "robot.payload_inertia": None,
    })  # fmt: skip


@dataclasses.dataclass
class ReplayLoop:
    """Handles to a built replay diagram."""

    diagram: object
    scenario: object
    plant: object
    reference_filter: object
    command_delay: object
    loggers: dict
    scene_graph: object
    q0: np.ndarray


def MakeReplayDiagram(scenario, plan: ReplayPlan, *, meshcat=None) -> ReplayLoop:
    """The replay's diagram: a ``TrajectorySource`` of ``plan``'s joint reference (first-
    order hold between the tick samples) into ``simulate``'s position loop
    (:func:`drake_admittance.diagram.AddLwr4PlusWithPositionControl`, with the protective
    stop) for ``scenario`` (:func:`replay_scenario`), logged every tick: ``q_ref``,
    ``state``, ``tau``, ``protective_stop``."""
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    from drake_admittance.diagram import (
        AddLoggers,
        AddLwr4PlusWithPositionControl,
        AddProtectiveStop,
    )

    builder = DiagramBuilder()
    plant, scene_graph, _ctrl, q_bar_input, pos = AddLwr4PlusWithPositionControl(builder, scenario)
    stop = AddProtectiveStop(builder, scenario, plant, pos)
    source = builder.AddNamedSystem(
        "replay_reference",
        TrajectorySource(PiecewisePolynomial.FirstOrderHold(plan.t, plan.q.T)),
    )
    builder.Connect(source.get_output_port(), q_bar_input)
    sources = {
        "q_ref": source.get_output_port(),
        "state": plant.get_state_output_port(),
        "tau": plant.get_net_actuation_output_port(),
    }
    if stop is not None:
        sources["protective_stop"] = stop.get_protective_stop_output_port()
    loggers = AddLoggers(builder, sources, scenario.controller.period)
    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer

        MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat)
    diagram = builder.Build()
    diagram.set_name(f"replay_{scenario.name}")
    return ReplayLoop(diagram, scenario, plant, pos["reference_filter"], pos["command_delay"],
                      loggers, scene_graph, np.array(scenario.robot.initial_positions))  # fmt: skip


def run_replay_loop(loop: ReplayLoop, *, progress: bool = False, on_chunk=None,
                    chunk: float = 0.1) -> dict:  # fmt: skip
    """Simulate ``loop`` for its scenario's duration; returns the log's arrays ``t``,
    ``q_ref``, ``q``, ``v``, ``tau``, ``protective_stop`` (one row per tick).
    ``on_chunk(context)`` is called after initialization and every ``chunk`` [s]."""
    from pydrake.systems.analysis import Simulator

    from drake_admittance.diagram import ConfigureSimulator, SetPositionLoopAtRest
    from drake_admittance.simulation import _progress_bar

    s = loop.scenario
    sim = Simulator(loop.diagram)
    ConfigureSimulator(sim, s)
    ctx = sim.get_mutable_context()
    SetPositionLoopAtRest(ctx, loop.plant, loop.reference_filter, loop.command_delay, loop.q0)
    sim.Initialize()
    bar = _progress_bar(s.name, s.duration) if progress else None
    try:
        if on_chunk is not None:
            on_chunk(ctx)
        k, t = 0, 0.0
        while t < s.duration - 1e-12:
            k += 1
            t = min(k * chunk, s.duration)
            sim.AdvanceTo(t)
            if on_chunk is not None:
                on_chunk(ctx)
            if bar is not None:
                bar.n = round(t, 3)
                bar.refresh()
    finally:
        if bar is not None:
            bar.close()
    logs = {k: v.FindLog(ctx) for k, v in loop.loggers.items()}
    n = min(lg.num_samples() for lg in logs.values())
    a = {"t": logs["q_ref"].sample_times()[:n].copy()}
    for key, lg in logs.items():
        a[key] = lg.data()[:, :n].T.copy()
    nq = loop.plant.num_positions()
    state = a.pop("state")
    a["q"], a["v"] = state[:, :nq], state[:, nq:]
    if "protective_stop" in a:
        a["protective_stop"] = a["protective_stop"][:, 0].astype(np.int8)
    return a


def replay_metrics(path: TaughtPath, plan: ReplayPlan, t, q, v, plant=None):
    """The replay's figures from its log: ``t`` (N,) [s], measured ``q`` (N, 7) [rad] and
    ``v`` (N, 7) [rad/s] (module docstring). The errors are the distances of every logged
    pose of E to the taught path; ``duration_s`` is when E arrived at the last keyframe
    (within the path's tolerance, and at rest) and stayed.

    Returns ``(metrics, series)``: the figures (JSON-serialisable) and, per logged tick,
    ``p_WE`` [m], ``speed`` [m/s], ``position_error`` [m], ``angle_error`` [rad] and
    ``where`` (the nearest point of the taught path, a fractional tick index)."""
    plant = robot.MakeLwr4PlusPlant(0.0) if plant is None else plant
    t = np.asarray(t, dtype=float)
    p, R = ee_poses(plant, q)
    pos, ang, where = distance_to_path(path.p_WE, path.R_WE, p, R)
    ratio = np.abs(np.asarray(v)) / robot.QDOT_LIMIT_RAD_S
    speed = np.r_[0.0, np.linalg.norm(np.diff(p, axis=0), axis=1) / np.diff(t)]
    at_end = ((np.linalg.norm(p - path.p_WE[-1], axis=1) <= path.tolerance_m)
              & (rotation_angles(R, path.R_WE[-1]) <= path.tolerance_rad)
              & (speed <= ARRIVAL_SPEED))  # fmt: skip
    away = np.flatnonzero(~at_end)
    arrived = bool(at_end[-1])
    duration = float(t[away[-1] + 1] - t[0]) if away.size and arrived else math.nan
    if away.size == 0:
        duration = 0.0
    ld = plan.toppra_duration
    metrics = {
        "max_path_error_mm": 1e3 * float(pos.max()),
        "max_angle_error_deg": math.degrees(float(ang.max())),
        "max_joint_velocity_ratio": float(ratio.max()),
        "max_joint_velocity_joint": int(np.unravel_index(np.argmax(ratio), ratio.shape)[1]) + 1,
        "max_speed_m_s": float(speed.max()),
        "duration_s": duration,
        "toppra_duration_s": ld,
        "duration_ratio": duration / ld if ld > 0 else math.nan,
        "arrived": arrived,
        "keyframes": int(len(path.keyframe_index)),
        "dwells": int(np.sum(path.keyframe_dwell)),
        "segments": len(plan.segments),
        "taught_duration_s": float(path.t[-1] - path.t[0]),
        "taught_length_m": float(arc_length(path.p_WE, path.R_WE)[-1]),
        "tolerance_mm": 1e3 * path.tolerance_m,
        "tolerance_deg": math.degrees(path.tolerance_rad),
        "limits": dataclasses.asdict(plan.limits),
    }
    series = {"p_WE": p, "speed": speed, "position_error": pos, "angle_error": ang,
              "where": where}  # fmt: skip
    return metrics, series


def plot_replay(path: TaughtPath, t_replay, series: dict, metrics: dict, out,
                stiff_windows=()) -> None:  # fmt: skip
    """The figure of a replay (PNG at ``out``): (a) the taught path (top view, x–y [mm]
    from the start; the hand's script dashed, keyframes dotted, dwells as squares) and the
    replayed one; (b) E's speed [mm/s] against time, taught (stiff windows shaded) and
    replayed, with the replay's speed limit; (c) the replay's distance to the taught path
    [mm] (and angle [°] when the path turns) against the taught path's length."""
    from drake_admittance.plotting import _plt

    plt = _plt()
    fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(14, 4.2), constrained_layout=True)
    p0 = path.p_WE[0]

    def mm(p):  # m in W → mm from the start
        return 1e3 * (np.asarray(p) - p0)

    taught, kp = mm(path.p_WE), mm(path.keyframe_p_WE)
    ax1.plot(taught[:, 0], taught[:, 1], color="0.6", lw=4, label="taught (measured)")
    if path.hand_p_WH is not None:
        hand = mm(path.hand_p_WH)
        ax1.plot(hand[:, 0], hand[:, 1], "--", color="tab:blue", lw=0.8, label="hand's script")
    replayed = mm(series["p_WE"])
    ax1.plot(replayed[:, 0], replayed[:, 1], color="tab:orange", lw=1.0, label="replayed")
    d = path.keyframe_dwell
    ax1.plot(kp[~d, 0], kp[~d, 1], ".", color="k", ms=4, label="keyframes")
    ax1.plot(kp[d, 0], kp[d, 1], "s", color="k", ms=5, mfc="none", label="dwells")
    ax1.set(xlabel="x [mm]", ylabel="y [mm]", title="(a) path, top view", aspect="equal")
    ax1.legend(fontsize=7, loc="best")
    speed = np.r_[0.0, np.linalg.norm(np.diff(path.p_WE, axis=0), axis=1) / np.diff(path.t)]
    for a, b in stiff_windows:
        ax2.axvspan(a, b, color="gold", alpha=0.25, lw=0)
    ax2.plot(path.t, 1e3 * speed, color="0.5", lw=0.8, label="taught (stiff arm shaded)")
    ax2.plot(t_replay, 1e3 * series["speed"], color="tab:orange", lw=1.0, label="replayed")
    ax2.axhline(1e3 * metrics["limits"]["max_speed"], ls="--", color="tab:red", lw=0.8,
                label="speed limit")  # fmt: skip
    ax2.set(xlabel="t [s]", ylabel="|ṗ_E| [mm/s]",
            title=f"(b) speed: replay {metrics['duration_s']:.2f} s, taught "
            f"{metrics['taught_duration_s']:.1f} s")  # fmt: skip
    ax2.legend(fontsize=7)
    s = arc_length(path.p_WE, path.R_WE)
    where = series["where"]
    s_at = np.interp(where, np.arange(len(s)), s)
    ax3.plot(s_at, 1e3 * series["position_error"], color="tab:orange", lw=0.8)
    ax3.set(xlabel="taught path length [m] (0.1 m per rad)", ylabel="distance [mm]",
            title=f"(c) replayed to taught: max {metrics['max_path_error_mm']:.2f} mm, "
            f"{metrics['max_angle_error_deg']:.2f}°")  # fmt: skip
    if np.ptp(rotation_angles(path.R_WE, path.R_WE[0])) > path.tolerance_rad:
        ax4 = ax3.twinx()
        ax4.plot(s_at, np.degrees(series["angle_error"]), color="tab:purple", lw=0.6)
        ax4.set_ylabel("angle [°]", color="tab:purple")
    fig.savefig(out, dpi=110)
    plt.close(fig)


#: Meshcat path of the replay's overlay
MESHCAT_PREFIX = "/teach"


def draw_taught_path(meshcat, path: TaughtPath, prefix: str = MESHCAT_PREFIX) -> None:
    """Draw ``path`` in ``meshcat`` under ``prefix``: ``taught_path`` a grey line through
    every tenth taught position of E, ``keyframes/k`` small black spheres (dwells larger and
    red), ``E`` an orange sphere the replay moves (:func:`run_replay`)."""
    from pydrake.geometry import Rgba, Sphere
    from pydrake.math import RigidTransform

    meshcat.Delete(prefix)
    points = np.vstack([path.p_WE[::10], path.p_WE[-1:]]).T
    meshcat.SetLine(f"{prefix}/taught_path", np.asfortranarray(points), 3.0,
                    Rgba(0.35, 0.35, 0.35, 1.0))  # fmt: skip
    for k, (p, dwell) in enumerate(zip(path.keyframe_p_WE, path.keyframe_dwell, strict=True)):
        shape, rgba = (Sphere(0.008), Rgba(0.85, 0.1, 0.1, 1.0)) if dwell else (
            Sphere(0.004), Rgba(0.05, 0.05, 0.05, 1.0))  # fmt: skip
        meshcat.SetObject(f"{prefix}/keyframes/{k}", shape, rgba)
        meshcat.SetTransform(f"{prefix}/keyframes/{k}", RigidTransform(p))
    meshcat.SetObject(f"{prefix}/E", Sphere(0.012), Rgba(1.0, 0.55, 0.0, 0.9))


@dataclasses.dataclass
class ReplayResult:
    """A replay: its ``plan``, the log's ``arrays``, ``metrics`` and per-tick ``series``
    (:func:`replay_metrics`), and the ``scenario`` it ran."""

    plan: ReplayPlan
    arrays: dict
    metrics: dict
    series: dict
    scenario: object

    def save(self, out_dir):
        """Write ``replay.npz`` (the log, the planned reference ``plan_t``/``plan_q``, the
        keyframe joints and the series) and ``metrics.json`` into ``out_dir``; returns it."""
        import json
        import pathlib

        out = pathlib.Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        arrays = {**self.arrays, **{f"replayed_{k}": v for k, v in self.series.items()},
                  "plan_t": self.plan.t, "plan_q": self.plan.q,
                  "keyframe_q": self.plan.keyframe_q}  # fmt: skip
        np.savez_compressed(out / "replay.npz", **arrays)
        (out / "metrics.json").write_text(json.dumps(self.metrics, indent=2) + "\n")
        return out


def run_replay(path: TaughtPath, limits: ReplayLimits | None = None, *, progress: bool = False,
               meshcat=None, live: bool = False, html=None) -> ReplayResult:  # fmt: skip
    """Plan and run the replay of ``path``; with ``meshcat`` (or ``live`` / ``html``, which
    make one on localhost) the arm is drawn following the taught path (recorded; ``live``:
    no faster than real time; ``html``: Meshcat's static replay page written there)."""
    import time

    scenario0 = path.scenario()
    plan = plan_replay(path, limits, scenario0.controller.period)
    scenario = replay_scenario(scenario0, plan.q[0], plan.t[-1])
    if meshcat is None and (live or html):
        from pydrake.geometry import Meshcat, MeshcatParams

        meshcat = Meshcat(MeshcatParams(host="localhost"))
    loop = MakeReplayDiagram(scenario, plan, meshcat=meshcat)
    on_chunk, visualizer = None, None
    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer
        from pydrake.math import RigidTransform

        from drake_admittance.visualization import CAMERA_POSE, OVERLAY_PERIOD

        meshcat.SetCameraPose(*CAMERA_POSE)
        if live:
            print(f"Meshcat: {meshcat.web_url()}", flush=True)
        draw_taught_path(meshcat, path)
        (visualizer,) = [s for s in loop.diagram.GetSystems() if isinstance(s, MeshcatVisualizer)]
        visualizer.StartRecording(set_transforms_while_recording=True)
        E = loop.plant.GetFrameByName(robot.EE_FRAME_NAME)
        wall0 = time.perf_counter()

        def on_chunk(context):
            t = context.get_time()
            X = E.CalcPoseInWorld(loop.plant.GetMyContextFromRoot(context))
            meshcat.SetTransform(f"{MESHCAT_PREFIX}/E", RigidTransform(X.translation()), t)
            ahead = t - (time.perf_counter() - wall0)
            if live and ahead > 0:
                time.sleep(ahead)

    arrays = run_replay_loop(loop, progress=progress, on_chunk=on_chunk,
                             chunk=OVERLAY_PERIOD if meshcat is not None else 0.1)  # fmt: skip
    metrics, series = replay_metrics(path, plan, arrays["t"], arrays["q"], arrays["v"])
    if "protective_stop" in arrays:
        stopped = np.flatnonzero(arrays["protective_stop"])
        metrics["protective_stop_time"] = float(arrays["t"][stopped[0]]) if stopped.size else None
    if visualizer is not None:
        visualizer.StopRecording()
        visualizer.PublishRecording()
        if html is not None:
            import pathlib

            out = pathlib.Path(html)
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_text(meshcat.StaticHtml(), encoding="utf-8")
        if live:
            _serve_until_enter(meshcat)
    return ReplayResult(plan, arrays, metrics, series, scenario)


def _serve_until_enter(meshcat) -> None:
    """Keep a live view up after the run (its Animations panel replays it) until Enter or
    Ctrl-C, when standard input is a terminal."""
    import sys

    if sys.stdin is None or not sys.stdin.isatty():
        return
    print(f"Meshcat: {meshcat.web_url()} (the replay replays from its Animations panel); "
          "press Enter or Ctrl-C to quit", flush=True)  # fmt: skip
    try:
        sys.stdin.readline()
    except KeyboardInterrupt:
        pass
