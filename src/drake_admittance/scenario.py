"""Scenarios: every number a closed-loop run needs, as dataclasses loaded from YAML.

A scenario file is loaded with ``pydrake.common.yaml.yaml_load_typed`` against
:class:`Scenario`; any field it leaves out keeps the default below, an unknown field is an
error. Shipped scenarios live in ``drake_admittance/scenarios/*.yaml`` (``fig2``,
``calibration``, ...); :func:`load_scenario` takes a shipped name or a file path.

Every 6-vector is rotational part first, ``[rx, ry, rz, x, y, z]`` (docs/design.md §Conventions).
Units are in
each field's comment. This module does not import pydrake at import time.
"""

import copy
import dataclasses
import importlib.resources
import math
import pathlib
from dataclasses import dataclass, field

from drake_admittance.core import _validate
from drake_admittance.params import core_params

SIX_ZERO = [0.0] * 6


def _six(*values) -> list[float]:
    return [float(v) for v in values]


DOF_NAMES = _validate.DOF_NAMES  # the 6-vector order (docs/design.md §Conventions)


def first_active_dof(active_dofs) -> int:
    """Index in ``[rx, ry, rz, x, y, z]`` of the first true entry of ``active_dofs`` (six
    booleans, e.g. ``controller.active_dofs`` or a log's ``active_dofs`` array): the DOF
    that metrics, plots and sweeps report. Raises ``ValueError`` when none is active."""
    for k, active in enumerate(active_dofs):
        if active:
            return k
    raise ValueError(f"active_dofs: needs at least one active DOF, got {list(active_dofs)!r}")


@dataclass
class Episode:
    """One stiffening of the human arm: relaxed → ramp up → stiff → ramp down → relaxed."""

    start: float = 3.0  # s, when the stiffening ramp begins
    ramp_up: float = 0.3  # s, relaxed → stiff (linear in stiffness and damping)
    hold: float = 2.0  # s, stiff
    ramp_down: float = 0.5  # s, stiff → relaxed


@dataclass
class HandMotion:
    """The hand's intended motion x_h(t): a sum of sines about the start pose, per DOF."""

    amplitudes: list[list[float]] = field(default_factory=lambda: [_six(0, 0, 0, 0.1, 0, 0)])
    # ^ rad (rotational) and m (translational): one 6-vector per sine component
    frequencies: list[float] = field(default_factory=lambda: [0.3])  # Hz, one per component
    phases: list[float] = field(default_factory=lambda: [0.0])  # rad, one per component
    ramp_in: float = 1.0  # s, the amplitude fades in over this time from 0 (no start jolt)


@dataclass
class ViaPoint:
    """One pose the hand guides the handle to (``human.via_points``): reached from the
    previous one (the start pose for the first) by a minimum-jerk move, then held
    (:mod:`drake_admittance.core.viapoints`)."""

    offset: list[float] = field(default_factory=lambda: list(SIX_ZERO))
    # ^ rad (rotation vector in W), m: the pose's offset [rx, ry, rz, x, y, z] from the start
    # pose (orientation exp(offset[:3]) R_0, position p_0 + offset[3:])
    move: float = 1.0  # s, duration of the minimum-jerk move to this pose (> 0)
    dwell: float = 1.0  # s, how long the hand holds this pose before the next move (≥ 0)


@dataclass
class HumanParams:
    """Spring-damper hand F = K_h(t)(x_h(t) − x) + D_h(t)(ẋ_h(t) − ẋ) (docs/design.md §Closed
    loop)."""

    relaxed_stiffness: list[float] = field(default_factory=lambda: _six(0, 0, 0, 250, 0, 0))
    # ^ N·m/rad (rotational), N/m (translational)
    stiff_stiffness: list[float] = field(default_factory=lambda: _six(0, 0, 0, 2500, 0, 0))
    # ^ N·m/rad, N/m: the co-contracted arm
    relaxed_damping: list[float] = field(default_factory=lambda: _six(0, 0, 0, 5, 0, 0))
    # ^ N·m·s/rad, N·s/m
    stiff_damping: list[float] = field(default_factory=lambda: _six(0, 0, 0, 5, 0, 0))
    # ^ N·m·s/rad, N·s/m
    episodes: list[Episode] = field(default_factory=list)  # stiffening episodes
    motion: HandMotion = field(default_factory=HandMotion)
    via_points: list[ViaPoint] = field(default_factory=list)
    # ^ when not empty, the hand's intended motion goes through these poses instead of
    # ``motion``'s sines (then leave ``motion`` out): a teaching hand (``drake-admittance teach``)
    hand_mass: float = 0.0
    # ^ kg, mass of the hand gripping the handle, its centre of mass at E (moves with the
    # handle; the human carries its weight). 0 = the massless hand of the calibrated loop
    hand_inertia: list[float] = field(default_factory=lambda: [2e-3, 2e-3, 2e-3])
    # ^ kg·m², the hand's principal moments of inertia about E's axes x, y, z: it adds to the
    # handle's 1.35e-4 kg·m² about the handle axis, which alone makes a rotational
    # spring-damper on link 7 explode at h = 1 ms (see docs/safety.md)
    max_force: float = 150.0
    # ^ N, the largest force the hand can push or pull with (the norm of the translational
    # part of F; the spring-damper saturates there like a muscle at its maximum voluntary
    # force). Without a bound a hand whose intended motion runs on against a stopped arm
    # stretches its spring to 400 N and overpowers the joints (see docs/safety.md)
    max_torque: float = 10.0
    # ^ N·m, the largest torque the hand can twist the handle with (norm of the rotational
    # part of F: a forearm's pronation/supination strength)


@dataclass
class SensorParams:
    """The F/T sensor between the hand and the admittance's ``wrench`` input."""

    noise_std: list[float] = field(default_factory=lambda: _six(0, 0, 0, 0.02, 0.02, 0.02))
    # ^ N·m, N: white Gaussian noise per sample, standard deviation
    cutoff_frequency: float = 200.0  # Hz, first-order low-pass of the sensed wrench (0 = none)
    # ^ the noise, the low-pass and injected faults run at the plant's rate (robot.time_step)
    delay_ticks: int = 1  # control periods of extra delay on the sensed wrench (≥ 0)
    seed: int = 0  # noise seed


@dataclass
class FaultEvent:
    """One injected F/T-sensor fault (``SensorFaultInjector``, between the sensor's low-pass
    and its delay). Active on the ticks ``t_n ∈ [start, start + duration)``, at least one.

    - ``spike``: adds ``magnitude · direction`` (a single tick when ``duration ≤ h``);
    - ``nan``: every component NaN;
    - ``frozen``: the sensor repeats the sample of the event's first tick;
    - ``bias``: adds ``magnitude · direction`` for the whole event (a step, then back).
    """

    kind: str = "spike"  # spike | nan | frozen | bias
    start: float = 1.0  # s, first affected sample
    duration: float = 0.0  # s, how long (≤ h: one sample)
    magnitude: float = 0.0  # N (N·m along rotational directions): spike height, bias step
    direction: list[float] = field(default_factory=lambda: _six(0, 0, 0, 1, 0, 0))
    # ^ -, the 6-vector that ``magnitude`` scales (spike, bias; ignored by nan, frozen)


@dataclass
class SensorFaults:
    """Injected sensor faults (default none: the sensor is healthy)."""

    events: list[FaultEvent] = field(default_factory=list)


@dataclass
class LoopLimit:
    """The position loop's stability limit for one DOF kind, measured by ``drake-admittance
    identify`` (docs/identify.md): an admittance with ``d = R_d m`` held by an arm of
    stiffness ``K`` and damping ``D_h`` is stable while
    ``R_d m > T K K_p/(K + K_p) − s(K) D_h``, the loop's own stiffness ``K_p`` in series with
    the arm's, and the share ``s`` of the hand's damping that acts like the admittance's own
    (piecewise linear in ``K`` between the measured points, constant beyond them)."""

    lag: float = 0.02514  # s, T
    loop_stiffness: float = 9870.0  # N/m (N·m/rad rotational), K_p
    stiffness: list[float] = field(default_factory=lambda: [500.0, 2000.0, 5000.0])
    # ^ N/m (N·m/rad), the arm stiffnesses where the share was measured (increasing)
    damping_share: list[float] = field(default_factory=lambda: [0.066, 0.461, 0.436])
    # ^ -, s at those stiffnesses (1 would be the pure-delay rule d + D_h > K T)


def _limit(lag, kp, stiffness, share):
    return field(default_factory=lambda: LoopLimit(lag, kp, list(stiffness), list(share)))


@dataclass
class StabilityLimit:
    """:class:`LoopLimit` per DOF, rotational first. The defaults are the shipped LWR 4+
    loop's (these ``robot`` defaults, as in fig2): ``drake-admittance identify --dofs all``
    with the hand damping at 50 N·s/m and 1 N·m·s/rad (327 runs, 183 s on 2 workers)."""

    rx: LoopLimit = _limit(0.02515, 364.8, [5, 20, 80], [-0.038, 0.265, 0.596])
    ry: LoopLimit = _limit(0.02525, 266.5, [5, 20, 80], [-0.039, 0.258, 0.544])
    rz: LoopLimit = _limit(0.02549, 58.42, [5, 20, 80], [-0.039, 0.184, 0.204])
    x: LoopLimit = _limit(0.02514, 9870.0, [500, 2000, 5000], [0.066, 0.461, 0.436])
    y: LoopLimit = _limit(0.02518, 13510.0, [500, 2000, 5000], [0.069, 0.497, 0.512])
    z: LoopLimit = _limit(0.02518, 93670.0, [500, 2000, 5000], [0.076, 0.596, 0.780])


@dataclass
class RobotParams:
    """The LWR 4+ and its low-level position loop (docs/design.md §Closed loop)."""

    time_step: float = 1e-3
    # ^ s, discrete MultibodyPlant period (LWR 4+ FRI: 1 kHz); the hand, the F/T sensor's
    # noise and low-pass, the reference low-pass and the protective stop run at it too
    initial_positions: list[float] = field(
        default_factory=lambda: [0.0, -0.5, 0.0, 1.5, 0.0, 2.0 - math.pi, 0.0]
    )  # rad, q(0) (default: robot.Q_HOME)
    position_loop_frequency: float = 30.0  # Hz, inverse-dynamics loop: kp = (2πf)², kd = 2ζ(2πf)
    position_loop_damping_ratio: float = 0.7  # -, ζ of the inverse-dynamics loop
    payload_mass: float | None = None
    # ^ kg, the load data of the position loop's model beyond the URDF's 0.3 kg handle: a
    # weightless mass at E (the robot does not carry the hand's weight). None = human.hand_mass,
    # what the simulated plant carries at E (docs/safety.md, section 5)
    payload_inertia: list[float] | None = None
    # ^ kg·m², that payload's principal moments about E's x, y, z. None = human.hand_inertia:
    # left out, the inverse-dynamics gains of joint 7 (kp·M₇₇) drop 10× (7.9 N·m/rad)
    reference_bandwidth: float = 12.0  # Hz, 2nd-order low-pass on q̄ (the real robot's bandwidth)
    reference_damping_ratio: float = 0.7  # -, ζ of that low-pass
    command_delay_ticks: int = 1  # control periods of delay on the joint command (≥ 0)
    stability_limit: StabilityLimit = field(default_factory=StabilityLimit)
    # ^ the loop's measured stability limit per DOF kind (``identify``), which the
    # ``scheduled`` strategy keeps the inertia above
    protective_stop: bool = True
    # ^ -, the controller's protective stop: trip on a joint velocity/torque limit, then
    # brake and hold the measured position (latched; docs/safety.md)
    stop_velocity_fraction: float = 0.95
    # ^ -, trip when a joint's |q̇| exceeds this fraction of its URDF velocity limit
    stop_torque_fraction: float = 0.99
    # ^ -, a joint's |τ| at or above this fraction of its URDF effort limit is "at the limit"
    stop_torque_ticks: int = 20
    # ^ plant periods (robot.time_step) of consecutive torque at the limit that trip (20 ms)
    stop_braking_time: float = 0.1
    # ^ s, the stop decelerates every joint uniformly to rest over this time, then holds
    # (0 = hold the measured position at once)
    ik: str = "dls"
    # ^ dls | diffik: the differential IK from the admittance's X_WE to q̄ — ``dls`` damped
    # least squares with scaled/clamped joint limits (cheap; fig2's stabilization metrics
    # within 0.3 % of DiffIK's), ``diffik`` Drake's QP-based
    # DifferentialInverseKinematicsIntegrator; see docs/speed.md


@dataclass
class HeuristicParams:
    """The ``heuristic`` strategy: the earlier rule of the paper's eq. (5), ref. [8].

    ``r = F − M ẍ − D ẋ`` on the active DOFs, with the sensed wrench ``F`` and the robot's
    measured ``ẋ, ẍ`` at E (``ee_sensor``) and the current ``M, D``; detected when
    ``‖r‖₂ > threshold``. The detection feeds the same ParameterAdapter as ``paper``.
    """

    threshold: float = 1.54  # N, ε of eq. (5): eq. (10)–(11) on its index over the 60 s
    # ^ calibration run with M(0), D(0) (``drake_admittance.compare.tune_heuristic``):
    # μ = −3.60, σ = 1.08–1.09 of ln‖r‖, 0.9999 quantile → 1.54 N (1.546 N on the 62 s run;
    # the log is valid: no outliers)


@dataclass
class ObserverParams:
    """The ``observer`` strategy: a frequency-domain instability index (Dimeas &
    Aspragathos 2016, as in the fzi ``cartesian_controllers`` stability observer) that
    raises damping only; see :mod:`drake_admittance.core.observer`."""

    sample_rate: float = 500.0  # Hz, the observer's sampling rate (a divisor of 1/h)
    window: int = 128  # samples in the FFT window (256 ms at 500 Hz)
    crossover_frequency: float = 20.0  # Hz, above: the "high band" of I_ω
    rms_samples: int = 25  # samples in the force RMS of I_frms
    force_scale: float = 100.0  # N, I_frms = RMS(F) / force_scale
    decay: float = 0.99  # -, I_s ← I_ω I_frms + decay · I_s, per observer sample
    damping_gain: float = 20.0  # -, d = d(0) (1 + gain · max(0, I_s − threshold)), active DOFs
    # ^ chosen on fig2's first episode (1, 5, 20, 50 tried: 20 is the least that brings the
    # stiff-hold > 3 Hz velocity RMS near 50 mm/s)
    max_damping_factor: float = 20.0  # -, d ≤ max_damping_factor · d(0)
    threshold: float = 0.5  # -, I_s above which ``detected`` is 1 (metrics only)


@dataclass
class RobustStrategyParams:
    """The ``robust`` strategy: the paper's ψ, ε, tank and forgetting factor, run as events
    (:mod:`drake_admittance.core.robust_adapter` gives each mechanism and its reason; it
    uses ``controller.threshold`` as ε and the controller's bounds, ``m̄``, ``δ``)."""

    hold_off: float = 0.08  # s, events at least this far apart (detections between: same burst)
    step_ratio: float = 3.0  # -, an event's target inertia is step_ratio · m on the raised DOFs
    max_inertia: list[float] = field(default_factory=lambda: _six(1, 1, 1, 15, 15, 15))
    # ^ kg·m², kg: cap of the target inertia (≥ nominal_inertia)
    component_time_constant: float = 0.02  # s, averaging of each DOF's ψ component power
    share_floor: float = 0.5  # -, an event raises DOFs with ≥ this share of the top power
    dwell: float = 2.0  # s, inertia held after the last event before β pulls it back
    forgetting_factor: float = 0.995  # -, β per period after the dwell (τ = −h/ln β)
    return_acceleration: float = 0.15
    # ^ m/s²: on translational DOFs the decay changes the admittance's steady speed
    # F/(R_d m) by at most this per second
    return_angular_acceleration: float = 1.5
    # ^ rad/s²: the same on rotational DOFs (1.5 rad/s² = 0.15 m/s² at a 0.1 m grip radius)
    oscillation_band: float = 3.0  # Hz, high-pass of the ψ components (events, allocation)
    band_fraction: float = 0.15
    # ^ -, an event needs the ψ components' RMS above oscillation_band ≥ band_fraction · ε
    quiet_fraction: float = 0.75  # -, the return to m(0) pauses while ψ ≥ quiet_fraction · ε
    renewal_fraction: float = 0.9
    # ^ -, while a step is held (dwell), a new event needs the band RMS ≥ this · its RMS at
    # the last event (an oscillation the step did not stop)
    surge_ratio: float = 2.0
    # ^ -, a band RMS ≥ this · its RMS at the last event starts an event after surge_delay
    surge_delay: float = 0.02  # s, shortest gap between events when the oscillation surges
    peak_memory: float = 1.0
    # ^ s, time constant with which the peak of renewal_fraction forgets (.inf: never), so an
    # oscillation a step slowed but did not stop gets another step
    sibling_fraction: float = 0.15
    # ^ -, while a step is held, an active DOF still at m(0) whose ψ component carries a band
    # RMS ≥ sibling_fraction · ε gets its own step (0: off)
    persist_time: float = 0.3
    # ^ s, while a step is held, a DOF still ringing this long after the last event gets
    # another step even below its peak
    persist_fraction: float = 1.0  # -, ... when its band RMS is ≥ persist_fraction · ε (0: off)
    restore_fraction: float = 1.0
    # ^ -, an event while the step decays climbs back to at least restore_fraction · the step
    # held when the decay began (0: off)
    ring_fraction: float = 0.3
    # ^ -, within the dwell, a DOF whose band RMS averaged over persist_time stays ≥
    # ring_fraction · ε, not decaying, gets another step (0: off)
    onset_fraction: float = 0.4
    # ^ -, the ψ components' band RMS ≥ onset_fraction · ε is a detection even while ψ ≤ ε
    # (0: off): an oscillation growing under a lively hand's tracking error
    probe_time: float = 0.15
    # ^ s, the decay stops this long at one step_ratio below the held step to see whether the
    # oscillation wakes up (0: off)
    wake_ratio: float = 2.0
    # ^ -, ... it has when the band RMS reaches wake_ratio · its smallest since the decay began
    wake_fraction: float = 0.2  # -, ... and wake_fraction · ε; then the held step comes back
    wake_hold: float = 0.3  # s, ... and is held this long before the decay (and probe) resume
    heavy_dwell: float = 1.6
    # ^ s, the dwell while some active DOF holds more than step_ratio² · m(0) (a third rung):
    # its longer decay starts sooner (0: off)


@dataclass
class ScheduledStrategyParams:
    """The ``scheduled`` strategy: the inertia kept at ``stability_margin`` times the critical
    inertia of the arm's stiffness, estimated online, behind the loop's measured lag
    ``robot.stability_limit`` (:mod:`drake_admittance.core.scheduled`; it uses the controller's ε,
    bounds, ``m̄``, ``δ`` and the F/T sensor's low-pass and delay)."""

    stability_margin: float = 1.15
    # ^ -, ρ: the inertia kept, in critical inertias K̂ T / R_d of the identified lag (the hand's
    # damping, which the rule leaves out, adds its own margin)
    estimator_time: float = 0.1  # s, the stiffness estimator's memory
    estimator_band: float = 4.0  # Hz, the high-pass below which the hand's own motion lies
    return_acceleration: float = 0.15
    # ^ m/s²: a fall changes the admittance's steady speed F/(R_d m) by at most this per second
    # (10× in rad/s² on rotational DOFs: the same at a 0.1 m grip radius)
    probe_amplitude: float = 20e-6
    # ^ m: a sinusoid on the reference pose of each active DOF (10× in rad on rotational ones),
    # the motion the estimator reads the arm from (0: off)
    probe_frequency: float = 13.0  # Hz, the probe's frequency (above the loop's own mode)
    max_inertia: list[float] = field(default_factory=lambda: _six(1, 1, 1, 15, 15, 15))
    # ^ kg·m², kg: cap of the scheduled inertia (≥ nominal_inertia)
    schedule: str = "inertia"
    # ^ what the law raises: "inertia" (m to ρ K̂ T / R_d, d = R_d m, paid from the tank) or
    # "damping" (m stays m(0), d to ρ K̂ T; experimental)


STRATEGIES = ("fixed", "heuristic", "observer", "paper", "robust", "scheduled")
IK_KINDS = ("dls", "diffik")


@dataclass
class ControllerParams:
    """The four controller blocks (docs/design.md §Controller blocks)."""

    period: float = 1e-3
    # ^ s, h: control period of the four blocks, the wrench guard, the IK, the measured EE
    # motion and the log's rows (the robot's status period over LCM: 0.005 for an iiwa
    # through its driver); the plant side runs at robot.time_step
    active_dofs: list[bool] = field(
        default_factory=lambda: [False, False, False, True, False, False]
    )
    # ^ which DOFs the admittance moves (others: zero reference velocity)
    nominal_inertia: list[float] = field(
        default_factory=lambda: _six(0.05, 0.05, 0.05, 0.5, 0.5, 0.5)
    )
    # ^ m(0): kg·m² (rotational), kg (translational)
    nominal_damping: list[float] = field(default_factory=lambda: _six(0.5, 0.5, 0.5, 5, 5, 5))
    # ^ d(0): N·m·s/rad, N·s/m
    threshold: float = 0.1277
    # ^ -, ε of eq. (9) that the selected ``strategy``'s detector compares ψ against: the
    # default is the ``robust`` ε that ``drake-admittance tune`` (tail model, 6 false alarms
    # per minute) prints for the shipped ``calibration`` run (benchmarks/calibrate_scenarios.py).
    # A new arm or motion needs its own: calibration run → ``tune`` → this field
    velocity_bounds: list[float] = field(default_factory=lambda: _six(3, 3, 3, 1.5, 1.5, 1.5))
    # ^ Ẋ: rad/s, m/s (Assumption 1)
    acceleration_bounds: list[float] = field(default_factory=lambda: _six(30, 30, 30, 15, 15, 15))
    # ^ Ẍ: rad/s², m/s²
    weights: list[float] | None = None
    # ^ -, α of eq. (19): non-negative, sum 1 (within 1e-3, then divided by the sum);
    # None (the default): equal over active_dofs
    max_inertia_step: list[float] = field(default_factory=lambda: _six(0.5, 0.5, 0.5, 5, 5, 5))
    # ^ m̄ of eq. (21): kg·m², kg per period
    forgetting_factor: float = 0.995  # -, β of eq. (24), per period
    initial_energy: float = 2.0  # J, T(0)
    min_energy: float = 0.1  # J, δ
    max_energy: float = 4.0  # J, T̄
    adaptation: bool = True  # False: constant M, D (the adapter is disabled)
    wrench_limit: list[float] = field(default_factory=lambda: _six(10, 10, 10, 100, 100, 100))
    # ^ N·m, N: WrenchGuard saturation bound per component of the sensed wrench
    frozen_ticks: int = 20
    # ^ periods of bit-identical consecutive wrench samples that mean a frozen sensor
    # (0 = off; off anyway when the sensor has no noise: then nothing tells frozen from still)
    fault_recovery_ticks: int = 100
    # ^ periods of good samples after a non-finite/frozen fault over which the wrench fades
    # back in linearly from zero (the fault code stays raised meanwhile)
    strategy: str = "robust"
    # ^ fixed | heuristic | observer | paper | robust: what adapts M, D (``drake-admittance
    # compare``; default ``robust``, the paper's literal eq. 20–25 is ``paper``); ``fixed``,
    # like ``adaptation: false`` with any strategy, keeps M = M(0), D = D(0). ``threshold``
    # is the ε the selected strategy's detector compares ψ against (``paper``, ``robust``,
    # ``fixed``'s flag), the ε ``drake-admittance tune`` prints (``--model tail``, its
    # default, for ``robust``; ``--model lognormal`` for ``paper``)
    heuristic: HeuristicParams = field(default_factory=HeuristicParams)
    observer: ObserverParams = field(default_factory=ObserverParams)
    robust: RobustStrategyParams = field(default_factory=RobustStrategyParams)
    scheduled: ScheduledStrategyParams = field(default_factory=ScheduledStrategyParams)
    strategy_thresholds: dict[str, float] = field(default_factory=dict)
    # ^ -, strategy name → the ε that strategy's detector uses when this scenario is switched to
    # it (``compare``, ``sweep``, ``stress``, :func:`with_strategy`): each strategy keeps its own
    # tuning (``paper``: the lognormal of eq. 11; ``robust``: the tail model), tuned on the same
    # calibration run. ``threshold`` stays the ε of the selected ``strategy``.


@dataclass
class Scenario:
    """A closed-loop run: robot, human, sensor, controller and its length."""

    name: str = "custom"  # -, label for logs and plots
    description: str = ""  # -, one line for humans
    duration: float = 10.0  # s, simulated time
    robot: RobotParams = field(default_factory=RobotParams)
    human: HumanParams = field(default_factory=HumanParams)
    sensor: SensorParams = field(default_factory=SensorParams)
    controller: ControllerParams = field(default_factory=ControllerParams)
    faults: SensorFaults = field(default_factory=SensorFaults)


def shipped_scenarios() -> dict[str, pathlib.Path]:
    """Shipped scenario names → YAML paths."""
    root = pathlib.Path(str(importlib.resources.files("drake_admittance.scenarios")))
    return {p.stem: p for p in sorted(root.glob("*.yaml"))}


def load_scenario(name_or_path: str | pathlib.Path) -> Scenario:
    """Load a shipped scenario by name (``fig2``) or a YAML file by path.

    Raises:
        FileNotFoundError: no such shipped scenario or file.
        ValueError: the YAML does not match :class:`Scenario` or breaks a rule of
            :func:`validate_scenario` (the message names the field).
    """
    from pydrake.common.yaml import yaml_load_typed

    shipped = shipped_scenarios()
    path = shipped.get(str(name_or_path)) or pathlib.Path(name_or_path)
    if not path.is_file():
        raise FileNotFoundError(
            f"no scenario {str(name_or_path)!r}: not a shipped one ({', '.join(shipped)}) "
            "and not a file"
        )
    from pydrake.common.yaml import yaml_load

    try:
        raw = yaml_load(filename=str(path))
    except Exception as e:  # a YAML syntax error: keep its "line L, column C"
        raise ValueError(f"{path.name}: {' '.join(str(e).split())}") from None
    if not isinstance(raw, dict):
        raise ValueError(f"{path.name}: expected a mapping of scenario fields, got {raw!r}")
    _check_fields(raw, Scenario, "", path.name)
    try:
        scenario = yaml_load_typed(schema=Scenario, filename=str(path))
    except Exception as e:  # yaml_load_typed raises RuntimeError/TypeError/ValueError
        raise ValueError(f"{path.name}: {str(e).strip().splitlines()[0]}") from None
    validate_scenario(scenario)
    return scenario


def _check_fields(raw, schema, where: str, filename: str) -> None:
    """Raise ``ValueError("<file>: <dotted.field>: <rule>")`` for the first unknown field or
    wrongly typed value of the raw YAML tree ``raw`` against the dataclass ``schema``
    (``yaml_load_typed``'s own messages do not say where the bad value is)."""
    import typing

    def fail(name, rule, value):
        raise ValueError(f"{filename}: {name or '<root>'}: {rule}, got {value!r}")

    def check(value, tp, name):
        origin = typing.get_origin(tp)
        if dataclasses.is_dataclass(tp):
            if not isinstance(value, dict):
                fail(name, f"expected a mapping of {tp.__name__} fields", value)
            hints = typing.get_type_hints(tp)
            for key, v in value.items():
                sub = f"{name}.{key}" if name else str(key)
                if key not in hints:
                    known = ", ".join(f.name for f in dataclasses.fields(tp))
                    fail(sub, f"unknown field (known: {known})", v)
                check(v, hints[key], sub)
        elif origin is list:
            if not isinstance(value, list):
                fail(name, "expected a list", value)
            (item,) = typing.get_args(tp)
            for k, v in enumerate(value):
                check(v, item, f"{name}[{k}]")
        elif tp is bool:
            if not isinstance(value, bool):
                fail(name, "expected true or false", value)
        elif tp is int:
            if isinstance(value, bool) or not isinstance(value, int):
                fail(name, "expected an integer", value)
        elif tp is float:
            if isinstance(value, str):  # YAML 1.1 reads 1e-3 as a string; Drake converts it
                try:
                    float(value)
                except ValueError:
                    fail(name, "expected a number", value)
            elif isinstance(value, bool) or not isinstance(value, int | float):
                fail(name, "expected a number", value)
        elif tp is str:
            if not isinstance(value, str):
                fail(name, "expected a string", value)

    check(raw, schema, where)


def with_overrides(scenario: Scenario, **changes) -> Scenario:
    """A copy of ``scenario`` with dotted-path fields replaced, e.g.
    ``with_overrides(s, **{"controller.adaptation": False, "duration": 2.0})``.

    The copy is deep: it shares no list or nested dataclass with ``scenario`` nor with
    the values passed in, so changing one never changes the other."""
    s = copy.deepcopy(scenario)  # every nested dataclass and list: nothing shared
    for key, value in changes.items():
        obj = s
        *parents, leaf = key.split(".")
        for p in parents:
            obj = getattr(obj, p)
        if not hasattr(obj, leaf):
            raise ValueError(f"{key}: no such scenario field")
        setattr(obj, leaf, copy.deepcopy(value))
    validate_scenario(s)
    return s


def with_strategy(scenario: Scenario, strategy: str) -> Scenario:
    """``scenario`` run with ``strategy``: adaptation on (except for ``fixed``) and, when
    ``controller.strategy_thresholds`` names the strategy, that ε as ``controller.threshold``
    (so a strategy is never compared on another strategy's threshold)."""
    changes = {"controller.strategy": strategy, "controller.adaptation": strategy != "fixed"}
    eps = scenario.controller.strategy_thresholds.get(strategy)
    if eps is not None:
        changes["controller.threshold"] = float(eps)
    return with_overrides(scenario, **changes)


def _need(ok: bool, name: str, rule: str, value) -> None:
    if not ok:
        raise ValueError(f"{name}: {rule}, got {value!r}")


def _finite(x) -> bool:
    return isinstance(x, int | float) and math.isfinite(x)


def _check_six(name: str, vec, *, nonneg: bool = False) -> None:
    _need(len(vec) == 6, name, "must have 6 values [rx, ry, rz, x, y, z]", vec)
    for v in vec:
        _need(_finite(v), name, "must be finite numbers", vec)
        if nonneg:
            _need(v >= 0, name, "must be non-negative", vec)


def validate_scenario(s: Scenario) -> None:
    """Check the rules the dataclass types cannot express; raise ``ValueError`` naming the
    field and the rule.

    The controller's and the fault schedule's rules are the core blocks' own: they are
    checked by building the core parameters (:func:`drake_admittance.params.core_params`),
    whose errors carry the dotted field name. Only the rest (duration, robot, human, sensor,
    strategy) is checked here."""
    _need(_finite(s.duration) and s.duration > 0, "duration", "must be positive [s]", s.duration)
    _check_robot(s.robot)
    _check_human(s.human)
    _check_sensor(s.sensor)
    c = s.controller
    _need(
        c.strategy in STRATEGIES, "controller.strategy", f"must be one of {STRATEGIES}", c.strategy
    )
    for name, eps in c.strategy_thresholds.items():
        _need(
            name in STRATEGIES,
            "controller.strategy_thresholds",
            f"keys must be strategies {STRATEGIES}",
            name,
        )
        _need(
            _finite(eps) and eps > 0, f"controller.strategy_thresholds.{name}", "must be > 0", eps
        )
    core_params(s)  # every rule of the core blocks, named by the scenario field


def _check_robot(r: RobotParams) -> None:
    _need(
        _finite(r.time_step) and r.time_step > 0,
        "robot.time_step",
        "must be positive",
        r.time_step,
    )
    _need(
        len(r.initial_positions) == 7,
        "robot.initial_positions",
        "needs 7 joint angles",
        r.initial_positions,
    )
    for name in (
        "position_loop_frequency",
        "position_loop_damping_ratio",
        "reference_bandwidth",
        "reference_damping_ratio",
    ):
        v = getattr(r, name)
        _need(_finite(v) and v > 0, f"robot.{name}", "must be positive", v)
    if r.payload_mass is not None:
        _need(
            _finite(r.payload_mass) and r.payload_mass >= 0,
            "robot.payload_mass",
            "must be ≥ 0 [kg] (or null: human.hand_mass)",
            r.payload_mass,
        )
    if r.payload_inertia is not None:
        _check_principal_moments("robot.payload_inertia", r.payload_inertia)
    _need(
        r.command_delay_ticks >= 0,
        "robot.command_delay_ticks",
        "must be ≥ 0",
        r.command_delay_ticks,
    )
    for dof in DOF_NAMES:
        lim, where = getattr(r.stability_limit, dof), f"robot.stability_limit.{dof}"
        for name in ("lag", "loop_stiffness"):
            v = getattr(lim, name)
            _need(_finite(v) and v > 0, f"{where}.{name}", "must be positive", v)
        Ks, sh = lim.stiffness, lim.damping_share
        _need(len(Ks) >= 1 and all(_finite(K) and K > 0 for K in Ks)
              and all(a < b for a, b in zip(Ks, Ks[1:], strict=False)),
              f"{where}.stiffness", "needs increasing positive stiffnesses", Ks)  # fmt: skip
        _need(len(sh) == len(Ks) and all(_finite(x) and x <= 1 for x in sh),
              f"{where}.damping_share", "needs one share ≤ 1 per stiffness", sh)  # fmt: skip
    for name in ("stop_velocity_fraction", "stop_torque_fraction"):
        v = getattr(r, name)
        _need(_finite(v) and 0 < v <= 1, f"robot.{name}", "must lie in (0, 1]", v)
    _need(
        isinstance(r.stop_torque_ticks, int) and r.stop_torque_ticks >= 1,
        "robot.stop_torque_ticks",
        "must be an integer ≥ 1",
        r.stop_torque_ticks,
    )
    _need(
        _finite(r.stop_braking_time) and r.stop_braking_time >= 0,
        "robot.stop_braking_time",
        "must be ≥ 0 [s]",
        r.stop_braking_time,
    )
    _need(r.ik in IK_KINDS, "robot.ik", f"must be one of {IK_KINDS}", r.ik)


def _check_principal_moments(name: str, inertia) -> None:
    """Three non-negative principal moments [kg·m²] that a rigid body can have."""
    _need(
        len(inertia) == 3 and all(_finite(v) and v >= 0 for v in inertia),
        name,
        "needs 3 non-negative moments [kg·m²] about E's x, y, z",
        inertia,
    )
    Ix, Iy, Iz = inertia
    _need(
        Ix + Iy >= Iz and Iy + Iz >= Ix and Iz + Ix >= Iy,
        name,
        "must satisfy the triangle inequality of principal moments",
        inertia,
    )


def _check_human(h: HumanParams) -> None:
    for name in ("relaxed_stiffness", "stiff_stiffness", "relaxed_damping", "stiff_damping"):
        _check_six(f"human.{name}", getattr(h, name), nonneg=True)
    _need(
        _finite(h.hand_mass) and h.hand_mass >= 0,
        "human.hand_mass",
        "must be ≥ 0 [kg]",
        h.hand_mass,
    )
    _check_principal_moments("human.hand_inertia", h.hand_inertia)
    for name in ("max_force", "max_torque"):
        v = getattr(h, name)
        _need(
            isinstance(v, int | float) and not math.isnan(v) and v > 0,
            f"human.{name}",
            "must be > 0 (.inf for an unbounded hand) [N, N·m]",
            v,
        )
    for k, e in enumerate(h.episodes):
        for name in ("start", "ramp_up", "hold", "ramp_down"):
            v = getattr(e, name)
            _need(_finite(v) and v >= 0, f"human.episodes[{k}].{name}", "must be ≥ 0 [s]", v)
    m = h.motion
    n = len(m.frequencies)
    _need(
        len(m.amplitudes) == n and len(m.phases) == n,
        "human.motion",
        "amplitudes, frequencies and phases need one entry per sine",
        (len(m.amplitudes), n, len(m.phases)),
    )
    for k, a in enumerate(m.amplitudes):
        _check_six(f"human.motion.amplitudes[{k}]", a)
    for f in m.frequencies:
        _need(_finite(f) and f >= 0, "human.motion.frequencies", "must be ≥ 0 [Hz]", m.frequencies)
    _need(_finite(m.ramp_in) and m.ramp_in >= 0, "human.motion.ramp_in", "must be ≥ 0", m.ramp_in)
    _check_via_points(h)


def _check_via_points(h: HumanParams) -> None:
    if not h.via_points:
        return
    _need(
        h.motion == HandMotion(),
        "human.motion",
        "human.via_points replaces the sine motion: leave human.motion out",
        h.motion,
    )
    for k, v in enumerate(h.via_points):
        _check_six(f"human.via_points[{k}].offset", v.offset)
        _need(_finite(v.move) and v.move > 0, f"human.via_points[{k}].move", "must be > 0 [s]",
              v.move)  # fmt: skip
        _need(_finite(v.dwell) and v.dwell >= 0, f"human.via_points[{k}].dwell",
              "must be ≥ 0 [s]", v.dwell)  # fmt: skip


def _check_sensor(se: SensorParams) -> None:
    _check_six("sensor.noise_std", se.noise_std, nonneg=True)
    _need(
        _finite(se.cutoff_frequency) and se.cutoff_frequency >= 0,
        "sensor.cutoff_frequency",
        "must be ≥ 0 [Hz]",
        se.cutoff_frequency,
    )
    _need(se.delay_ticks >= 0, "sensor.delay_ticks", "must be ≥ 0", se.delay_ticks)
    _need(
        isinstance(se.seed, int) and 0 <= se.seed < 2**32,
        "sensor.seed",
        "must be an integer in [0, 2³²)",
        se.seed,
    )
