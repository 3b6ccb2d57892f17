"""The whole controller of one tick, Drake-free: for any 1 kHz loop (FRI, ros2_control, ...).

:class:`AdmittanceController` steps the four blocks (and, optionally, the wrench guard and the
passivity bookkeeping) exactly as the Drake diagram's discrete updates do. In the diagram every
block updates at the same tick ``n`` from the *states* of tick ``n`` of the others (every output
is a state output), so one tick is::

    F_n                = guard(raw F_n)                      (no delay; optional here)
    admittance_{n+1}   = admittance_step(adm_n, F_n, m_n, d_n)
    tank_{n+1}         = tank_step(tank_n, v_n, m_n, d_n)
    (ψ, detected)_{n+1} = detection_index(v_n, a_n, ẋ_n, ẍ_n)
    adapter_{n+1}      = adapter_step(adapter_n, detected_n, T_n, v_n)
    W_{n+1}            = W_n + h F_n · v_{n+1}

where ``v_n, a_n`` are the admittance's reference velocity and acceleration, ``m_n, d_n`` the
adapter's inertia and damping and ``ẋ_n, ẍ_n`` the measured end-effector velocity and
acceleration. :meth:`AdmittanceController.step` takes ``(F_n, ẋ_n, ẍ_n)`` and returns the
values of tick ``n + 1`` (:class:`ControllerOutput`): the reference pose ``X_WE`` to command
(through your IK) and everything the diagram logs. The diagram's log row ``n`` is the
:attr:`AdmittanceController.output` before the ``n``-th call (row 0 = the initial output).

Every 6-vector is rotational part first ``[rx, ry, rz, x, y, z]``; ``F`` is the wrench the human
applies on the robot at E, expressed in W [N·m, N]; velocities rad/s, m/s; accelerations
rad/s², m/s²; inertia kg·m², kg; damping N·m·s/rad, N·s/m; energies J.

Strategies: ``paper``, ``fixed`` (no adaptation), ``robust`` and ``scheduled``. With ``robust`` the
detector and the adapter are one block (:func:`drake_admittance.core.robust_adapter.robust_step`,
as the diagram's ``RobustAdapter``), which also reads ``T_n`` and the guarded ``F_n``::

    robust_{n+1} = robust_step(robust_n, v_n, a_n, ẋ_n, ẍ_n, T_n, F_n)   (m_n, d_n its state)

``scheduled`` likewise (:func:`drake_admittance.core.scheduled.scheduled_step`, as the
diagram's ``ScheduledAdapter``, with the admittance's own ``v_n`` as the tank books it)::

    scheduled_{n+1} = scheduled_step(scheduled_n, v_n, a_n, ẋ_n, ẍ_n, T_n, F_n, v_n)

Its probe is added to the reference pose by the caller, at the time of the tick it commands
(:func:`drake_admittance.core.scheduled.probe_offset`), not to the admittance's state.

**Hold** (a protective stop holds the arm; :mod:`drake_admittance.core.hold`): a tick with
``hold=True`` and the measured pose ``X_WE`` steps no block but the guard and the tank: the
reference becomes ``X_WE`` with ``v = a = K = 0``, ψ = 0 and nothing detected, ``m, d`` held,
and the tank's step on ``v_n`` (0 from the second held tick on, so ``T`` stays). The next
tick without ``hold`` integrates from that pose at rest: the arm where it is. This is what
the diagram's blocks do with their ``stopped`` inputs fed from the protective stop.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from drake_admittance.core import adapter as _adapter
from drake_admittance.core import admittance as _admittance
from drake_admittance.core import detector as _detector
from drake_admittance.core import hold as _hold
from drake_admittance.core import passivity as _passivity
from drake_admittance.core import robust_adapter as _robust
from drake_admittance.core import scheduled as _scheduled
from drake_admittance.core import tank as _tank
from drake_admittance.core import wrench_guard as _guard


@dataclass(frozen=True)
class ControllerParams:
    """Constants of the four blocks (each validated by its own dataclass).

    Attributes:
        admittance, tank, detector, adapter: the blocks' parameters.
        adaptation: False holds ``m = m(0), d = d(0)`` (the ``fixed`` strategy).
        guard: the wrench guard's parameters, or None to take the wrench as given.
        measurement_delay_ticks: how many periods older the measured motion is than the
            reference (0 in the simulation; 1 over a message link, where the joint status of
            tick n arrives at n + 1): the detector then compares the measurement with the
            reference of the same instant, ``v_{n−1}, a_{n−1}``.
        robust: the ``robust`` strategy's parameters, or None for the paper's detector and
            adapter (``adaptation`` False then keeps ``m(0), d(0)`` while ψ still runs, as
            the diagram's ``RobustAdapter(enabled=False)``).
        scheduled: the ``scheduled`` strategy's parameters
            (:func:`drake_admittance.params.scheduled_params` of the scenario: they need the
            robot's stability limit and the sensor's), or None; not with ``robust``.
    """

    admittance: _admittance.AdmittanceParams
    tank: _tank.TankParams
    detector: _detector.DetectorParams
    adapter: _adapter.AdapterParams
    adaptation: bool = True
    guard: _guard.WrenchGuardParams | None = None
    measurement_delay_ticks: int = 0
    robust: _robust.RobustParams | None = None
    scheduled: _scheduled.ScheduledParams | None = None

    def __post_init__(self):
        if self.robust is not None and self.scheduled is not None:
            raise ValueError("robust, scheduled: one strategy at a time, got both")
        if self.measurement_delay_ticks not in (0, 1):
            raise ValueError(
                f"measurement_delay_ticks: must be 0 or 1, got {self.measurement_delay_ticks!r}"
            )

    @classmethod
    def from_core_params(
        cls, p, *, adaptation: bool = True, guard: bool = False, robust: bool = False
    ):
        """From :func:`drake_admittance.params.core_params`'s validated objects (the ones the
        diagram is built from); ``guard=True`` adds its wrench guard, ``robust=True`` runs its
        ``robust`` strategy."""
        return cls(p.admittance, p.tank, p.detector, p.adapter, bool(adaptation),
                   p.guard if guard else None, robust=p.robust if robust else None)  # fmt: skip

    @classmethod
    def from_config(cls, c, *, guard: bool = False, noisy_sensor: bool = True, scheduled=None):
        """From a scenario's ``controller`` section (any object with its attributes, e.g.
        ``scenario.controller``; read, not imported, so no pydrake). ``guard=True`` adds the
        wrench guard with the section's limit and tick counts; ``noisy_sensor=False`` turns its
        frozen check off, as the diagram does for a noise-free sensor. The ``scheduled``
        strategy needs scenario-level values: pass ``scheduled=params.scheduled_params(
        scenario)`` (a :class:`~drake_admittance.core.scheduled.ScheduledParams`)."""
        h = float(c.period)
        active = tuple(bool(a) for a in c.active_dofs)
        m0 = np.array(c.nominal_inertia, dtype=float)
        d0 = np.array(c.nominal_damping, dtype=float)
        strategy = getattr(c, "strategy", "paper")
        if strategy not in ("paper", "fixed", "robust", "scheduled"):
            raise ValueError(
                f"controller.strategy: the core controller implements 'paper', 'fixed', "
                f"'robust' and 'scheduled', got {strategy!r}"
            )
        if (strategy == "scheduled") != (scheduled is not None):
            raise ValueError(
                "scheduled: the 'scheduled' strategy needs its ScheduledParams "
                "(params.scheduled_params(scenario)), and no other strategy takes them; "
                f"strategy {strategy!r}, scheduled {type(scheduled).__name__}"
            )
        g = None
        if guard:
            g = _guard.WrenchGuardParams(
                tuple(c.wrench_limit),
                int(c.frozen_ticks) if noisy_sensor else 0,
                int(c.fault_recovery_ticks),
            )
        return cls(
            admittance=_admittance.AdmittanceParams(h, active),
            tank=_tank.TankParams(c.initial_energy, c.min_energy, c.max_energy, h),
            detector=_detector.DetectorParams(
                c.threshold,
                tuple(c.velocity_bounds),
                tuple(c.acceleration_bounds),
                tuple(d0 / m0),
                h,
                active,
            ),  # fmt: skip
            adapter=_adapter.AdapterParams(
                tuple(m0),
                tuple(d0),
                None if c.weights is None else tuple(c.weights),
                tuple(c.velocity_bounds),
                tuple(c.max_inertia_step),
                c.forgetting_factor,
                c.min_energy,
                h,
                active,
            ),  # fmt: skip
            adaptation=bool(c.adaptation) and strategy != "fixed",
            guard=g,
            robust=_robust.RobustParams.from_controller(c) if strategy == "robust" else None,
            scheduled=scheduled,
        )


class ControllerState(NamedTuple):
    """All the controller's state at tick ``n``."""

    admittance: _admittance.AdmittanceState
    tank: _tank.TankState
    adapter: _adapter.AdapterState
    psi: float  # ψ_n (from the inputs of tick n − 1)
    detected: bool  # ψ_n > ε
    port_work: float  # W_n [J]
    previous_wrench: np.ndarray  # F_{n−1} [N·m, N] (6)
    initial_storage: float  # H_0 = K_0 + T_0 [J]
    guard: _guard.WrenchGuardState
    fault: int  # guard code of the last step (0 without a guard)
    previous_reference_velocity: np.ndarray = np.zeros(6)  # v_{n−1} (measurement delay 1)
    previous_reference_acceleration: np.ndarray = np.zeros(6)  # a_{n−1}
    robust: _robust.RobustState | None = None  # the robust strategy's state (else None)
    scheduled: _scheduled.ScheduledState | None = None  # the scheduled strategy's (else None)

    def __deepcopy__(self, memo):
        # immutable by contract: every step builds new arrays and never writes into the old
        # ones, so a Drake context's per-tick copy of this state can share it
        return self


class ControllerOutput(NamedTuple):
    """The values of one tick (a log row). Pose: ``p_WE`` [m] (3), ``R_WE`` (3, 3)."""

    p_WE: np.ndarray
    R_WE: np.ndarray
    reference_velocity: np.ndarray
    reference_acceleration: np.ndarray
    kinetic_energy: float
    psi: float
    detected: bool
    inertia: np.ndarray
    damping: np.ndarray
    tank_energy: float
    deficit: float
    port_work: float
    passivity_margin: float
    fault: int


def controller_initial_state(params: ControllerParams, p_WE, R_WE=None) -> ControllerState:
    """At rest at the pose ``(p_WE, R_WE)`` [m] with ``m = m(0)``, ``T = T(0)``."""
    adm = _admittance.admittance_initial_state(p_WE, R_WE)
    adapt = _adapter.adapter_initial_state(params.adapter)
    tank = _tank.tank_initial_state(params.tank, adapt.inertia, adapt.damping)
    H0 = adm.kinetic_energy + tank.energy
    rob = None if params.robust is None else _robust.robust_initial_state(params.robust)
    sch = None
    if params.scheduled is not None:
        sch = _scheduled.scheduled_initial_state(params.scheduled)
    return ControllerState(
        adm, tank, adapt, 0.0, False, 0.0, np.zeros(6), H0, _guard.guard_initial_state(), 0,
        np.zeros(6), np.zeros(6), rob, sch,
    )  # fmt: skip


def _inertia_damping(state: ControllerState):
    """``(m_n, d_n)``: the adapter's, or the robust or scheduled strategy's."""
    src = state.robust if state.robust is not None else state.scheduled
    src = state.adapter if src is None else src
    return src.inertia, src.damping


def controller_output(state: ControllerState) -> ControllerOutput:
    """The log row of ``state``."""
    a = state.admittance
    storage = a.kinetic_energy + state.tank.energy
    m, d = _inertia_damping(state)
    return ControllerOutput(
        a.p_WE, a.R_WE, a.velocity, a.acceleration, a.kinetic_energy, state.psi, state.detected,
        m, d, state.tank.energy, state.tank.deficit,
        state.port_work,
        _passivity.passivity_margin(state.port_work, storage, state.initial_storage),
        state.fault,
    )  # fmt: skip


def controller_step(
    params: ControllerParams,
    state: ControllerState,
    wrench: np.ndarray,
    measured_velocity: np.ndarray,
    measured_acceleration: np.ndarray,
    *,
    hold: bool = False,
    X_WE=None,
    guarded: tuple | None = None,
) -> ControllerState:
    """One tick (see the module docstring); returns the state of tick ``n + 1``.

    Args:
        params: constants.
        state: state at tick ``n``.
        wrench: ``F_n`` [N·m, N] (6), the human's wrench on the robot at E, in W (raw when
            ``params.guard`` is set, else used as given and required finite).
        measured_velocity: ``ẋ_n``, measured ``V_WE`` [rad/s, m/s] (6).
        measured_acceleration: ``ẍ_n`` [rad/s², m/s²] (6).
        hold: a protective stop holds the arm: hold every block (module docstring,
            :mod:`drake_admittance.core.hold`) instead of stepping it.
        X_WE: with ``hold``, the measured pose of E in W the reference follows: a 4×4
            homogeneous transform (``[[R_WE, p_WE], [0, 1]]``, p in m) or the 12-vector
            ``[p_WE, R_WE row by row]``; None keeps the reference's own pose.
        guarded: ``(fault, guard state)`` of this tick's guard step when the caller took it
            (:func:`drake_admittance.core.wrench_guard.guard_step`, from ``state.guard``):
            ``wrench`` is its output, used as given (a float array (6,)); ``params.guard``
            is then not applied again.

    Raises:
        ValueError: a non-finite input (the state is not advanced).
    """
    if guarded is not None:  # the guard's step, taken by the caller
        F, (fault, guard) = wrench, guarded
    elif params.guard is not None:  # a copy: the guard keeps the sample in its state
        F, fault, guard = _guard.guard_step(
            params.guard, state.guard, np.array(wrench, dtype=float)
        )
    else:
        F, fault, guard = np.array(wrench, dtype=float).reshape(6), 0, state.guard
    xd = np.asarray(measured_velocity, dtype=float).reshape(6)
    xdd = np.asarray(measured_acceleration, dtype=float).reshape(6)
    # Σ x is finite if every entry is (NaN and ±inf propagate; a finite sum that overflows
    # goes to the exact check): far cheaper than np.isfinite(x).all() on the healthy path
    for name, x in (("wrench", F), ("measured_velocity", xd), ("measured_acceleration", xdd)):
        if not math.isfinite(sum(x.tolist())) and not np.isfinite(x).all():
            raise ValueError(f"{name}: must be finite, got {x.tolist()}")
    adm, tank, adapt = state.admittance, state.tank, state.adapter
    m, d = _inertia_damping(state)
    if hold:
        return _held(params, state, F, guard, fault, X_WE)
    adm_next = _admittance.admittance_step(params.admittance, adm, F, m, d)
    tank_next = _tank.tank_step(params.tank, tank, adm.velocity, m, d)
    if params.measurement_delay_ticks:
        ref_v, ref_a = state.previous_reference_velocity, state.previous_reference_acceleration
    else:
        ref_v, ref_a = adm.velocity, adm.acceleration
    adapt_next, rob_next, sch_next = adapt, None, None
    if state.scheduled is not None:
        sch_next = _scheduled_step(params, state.scheduled, ref_v, ref_a, xd, xdd,
                                   tank.energy, F, adm.velocity)  # fmt: skip
        psi, detected = sch_next.psi, sch_next.detected
    elif state.robust is not None:
        rob_next = _robust.robust_step(
            params.robust, state.robust, ref_v, ref_a, xd, xdd, tank.energy, F, adm.velocity
        )
        psi, detected = rob_next.psi, rob_next.detected
        if not params.adaptation:  # the detector runs, m and d hold (RobustAdapter)
            rob_next = _robust.detector_only(state.robust, rob_next)
    else:
        psi, detected = _detector.detection_index(params.detector, ref_v, ref_a, xd, xdd)
        if params.adaptation:
            adapt_next = _adapter.adapter_step(
                params.adapter, adapt, state.detected, tank.energy, adm.velocity
            )
    work = _passivity.port_work_step(
        state.port_work, F, adm_next.velocity, params.admittance.period
    )
    return ControllerState(
        adm_next, tank_next, adapt_next, psi, bool(detected), work, F, state.initial_storage,
        guard, int(fault), adm.velocity, adm.acceleration, rob_next, sch_next,
    )  # fmt: skip


def _scheduled_step(params: ControllerParams, s, ref_v, ref_a, xd, xdd, T, F, v):
    """The scheduled strategy's step, as the diagram's ``ScheduledAdapter``: with
    ``adaptation`` False the detector and the estimator run while ``Δm``, ``m``, ``d`` and
    ``m_{i−1}`` hold (``ScheduledAdapter(enabled=False)``)."""
    nxt = _scheduled.scheduled_step(params.scheduled, s, ref_v, ref_a, xd, xdd, T, F, v)
    if params.adaptation:
        return nxt
    return nxt._replace(delta_inertia=s.delta_inertia, inertia=s.inertia, damping=s.damping,
                        previous_inertia=s.previous_inertia)  # fmt: skip


def _measured_pose(X_WE, adm: _admittance.AdmittanceState):
    """``(p_WE, R_WE)`` of ``X_WE`` (4×4 or 12-vector; None: the reference's own pose)."""
    if X_WE is None:
        return adm.p_WE, adm.R_WE
    X = np.asarray(X_WE, dtype=float)
    if X.shape == (4, 4):
        p, R = X[:3, 3].copy(), X[:3, :3].copy()
    elif X.size == 12:
        p, R = _hold.pose_from_vector(X)
    else:
        raise ValueError(f"X_WE: expected a 4×4 transform or a 12-vector, got shape {X.shape}")
    if not (np.isfinite(p).all() and np.isfinite(R).all()):
        raise ValueError(f"X_WE: must be finite, got {X.tolist()}")
    return p, R


def _held(params, state: ControllerState, F, guard, fault, X_WE) -> ControllerState:
    """The state after a held tick (module docstring): reference at the measured pose, at
    rest; the tank steps on ``v_n`` (nothing to book once ``v`` is 0); ψ = 0, not detected;
    ``m, d`` held; no port work (``v_{n+1} = 0``)."""
    adm = state.admittance
    m, d = _inertia_damping(state)
    adm_next = _hold.admittance_hold(*_measured_pose(X_WE, adm))
    tank_next = _tank.tank_step(params.tank, state.tank, adm.velocity, m, d)
    rob_next = None if state.robust is None else _hold.robust_hold(state.robust)
    sch_next = None if state.scheduled is None else _hold.scheduled_hold(state.scheduled)
    work = _passivity.port_work_step(
        state.port_work, F, adm_next.velocity, params.admittance.period
    )
    return ControllerState(
        adm_next, tank_next, _hold.adapter_hold(state.adapter), 0.0, False, work, F,
        state.initial_storage, guard, int(fault), adm.velocity, adm.acceleration, rob_next,
        sch_next,
    )  # fmt: skip


#: length of :func:`state_to_vector`'s vector (without the robust strategy)
STATE_SIZE = 95
#: how many more entries the robust strategy's state adds
ROBUST_STATE_SIZE = 95


def state_size(params: ControllerParams) -> int:
    """Length of :func:`state_to_vector`'s vector for a controller with ``params``."""
    if params.scheduled is not None:
        return STATE_SIZE + _scheduled.scheduled_vector_size(params.scheduled)
    return STATE_SIZE + (0 if params.robust is None else ROBUST_STATE_SIZE)


def _extra_size(s: ControllerState) -> int:
    """How many entries the strategy's own state adds to the vector of ``s``."""
    if s.scheduled is not None:
        return _scheduled.VECTOR_SIZE + s.scheduled.delay.size
    return 0 if s.robust is None else ROBUST_STATE_SIZE


def _is_scheduled_size(n: int) -> bool:
    """A vector of ``n`` entries holds a scheduled strategy's state (any delay line)."""
    k = n - STATE_SIZE - _scheduled.VECTOR_SIZE
    return k >= 0 and k % 12 == 0


def _robust_into(r: _robust.RobustState, x: np.ndarray) -> None:
    """Write ``r`` into ``x`` (:data:`ROBUST_STATE_SIZE` floats; layout in
    :func:`state_to_vector`)."""
    for i, v in enumerate((r.delta_inertia, r.inertia, r.damping, r.previous_inertia,
                           r.target, r.weights, r.power, r.filter1, r.filter2)):  # fmt: skip
        x[6 * i : 6 * i + 6] = v
    x[54] = r.since_event
    x[55] = r.psi
    x[56] = 1.0 if r.detected else 0.0
    x[57] = r.events
    x[58] = r.event_band
    x[59:65] = 0.0 if r.peak_power is None else r.peak_power
    x[65:71] = _robust.raised_ticks(r)
    x[71:77] = 0.0 if r.held_step is None else r.held_step
    x[77:83] = 0.0 if r.slow_power is None else r.slow_power
    x[83:89] = -1.0 if r.probe is None else r.probe
    x[89:95] = 0.0 if r.decay_power is None else r.decay_power


def _robust_from_vector(x) -> _robust.RobustState:
    """The robust state in ``x`` (views of it: ``x`` must be a private copy)."""
    v = [x[6 * i : 6 * i + 6] for i in range(9)]
    return _robust.RobustState(
        v[0], v[1], v[2], v[3], v[4], v[5], v[6], int(x[54]), float(x[55]), bool(x[56] > 0.5),
        int(x[57]), v[7], v[8], float(x[58]), x[59:65], x[65:71], x[71:77], x[77:83],
        x[83:89], x[89:95],
    )  # fmt: skip


def state_to_vector(s: ControllerState, out: np.ndarray | None = None) -> np.ndarray:
    """The state as one float vector (:func:`state_size`), e.g. a Drake discrete state:
    ``[v a p R(9) K | T deficit m_prev d_prev | Δm m d m_prev | ψ detected W F_prev H₀ |
    guard previous repeats latched good | fault | v_{n−1} a_{n−1}]`` and, with the robust
    strategy, ``[Δm m d m_prev Δm* α' p filter1 filter2 | since ψ detected events |
    event_band peak_power(6) raised_since(6) held_step(6)
    slow_power(6) probe(6) decay_power(6)]``, with the scheduled strategy its
    :func:`~drake_admittance.core.scheduled.scheduled_to_vector` (``m, d`` at the same
    offsets as the robust strategy's); exact round trip with :func:`state_from_vector`.
    ``out``: a vector of that size to write into (e.g. a Drake discrete state's own),
    returned."""
    a, t, d, g = s.admittance, s.tank, s.adapter, s.guard
    x = np.empty(STATE_SIZE + _extra_size(s)) if out is None else out
    x[0:6], x[6:12], x[12:15] = a.velocity, a.acceleration, a.p_WE
    x[15:24] = np.asarray(a.R_WE).reshape(9)
    x[24], x[25], x[26] = a.kinetic_energy, t.energy, t.deficit
    x[27:33], x[33:39] = t.previous_inertia, t.previous_damping
    x[39:45], x[45:51], x[51:57], x[57:63] = (
        d.delta_inertia, d.inertia, d.damping, d.previous_inertia)  # fmt: skip
    x[63], x[64], x[65] = s.psi, 1.0 if s.detected else 0.0, s.port_work
    x[66:72], x[72], x[73:79] = s.previous_wrench, s.initial_storage, g.previous
    x[79], x[80], x[81], x[82] = g.repeats, g.latched, g.good, s.fault
    x[83:89], x[89:95] = s.previous_reference_velocity, s.previous_reference_acceleration
    if s.robust is not None:
        _robust_into(s.robust, x[STATE_SIZE:])
    elif s.scheduled is not None:
        _scheduled.scheduled_to_vector(s.scheduled, x[STATE_SIZE:])
    return x


def state_from_vector(x) -> ControllerState:
    """Inverse of :func:`state_to_vector` (copies; the vector may be reused)."""
    x = np.array(x, dtype=float)
    sch = _is_scheduled_size(x.size)
    if x.size not in (STATE_SIZE, STATE_SIZE + ROBUST_STATE_SIZE) and not sch:
        raise ValueError(
            f"x: a controller state has {STATE_SIZE}, {STATE_SIZE + ROBUST_STATE_SIZE} or "
            f"{STATE_SIZE + _scheduled.VECTOR_SIZE} + 12 k entries, got {x.size}"
        )
    rob = _robust_from_vector(x[STATE_SIZE:]) if x.size > STATE_SIZE and not sch else None
    sched = _scheduled.scheduled_from_vector(x[STATE_SIZE:]) if sch else None
    adm = _admittance.AdmittanceState(
        x[0:6], x[6:12], x[12:15], x[15:24].reshape(3, 3), float(x[24])
    )
    tank = _tank.TankState(float(x[25]), float(x[26]), x[27:33], x[33:39])
    adapt = _adapter.AdapterState(x[39:45], x[45:51], x[51:57], x[57:63])
    guard = _guard.WrenchGuardState(x[73:79], int(x[79]), int(x[80]), int(x[81]))
    return ControllerState(
        adm, tank, adapt, float(x[63]), bool(x[64] > 0.5), float(x[65]), x[66:72], float(x[72]),
        guard, int(x[82]), x[83:89], x[89:95], rob, sched,
    )  # fmt: skip


def outputs_from_state_rows(X) -> dict:
    """The logged arrays of :class:`ControllerOutput` from rows of
    :func:`state_to_vector` (``X``: (N, :func:`state_size`)), as views where they are
    columns: ``reference_velocity``, ``reference_acceleration`` (N, 6), ``kinetic_energy``,
    ``psi``, ``detected``, ``tank_energy``, ``deficit``, ``port_work``, ``passivity_margin``
    (N,), ``inertia``, ``damping`` (N, 6). Row ``n`` equals :func:`controller_output` of the
    row's state (the same arithmetic); with the scheduled strategy also ``arm_stiffness``
    (N, 6) [N·m/rad, N/m], its ``K̂``. So a Drake log of the packed state replaces one log per
    output."""
    X = np.asarray(X)
    ok = X.ndim == 2 and (X.shape[1] in (STATE_SIZE, STATE_SIZE + ROBUST_STATE_SIZE)
                          or _is_scheduled_size(X.shape[1]))  # fmt: skip
    if not ok:
        raise ValueError(
            f"X: rows of {STATE_SIZE}, {STATE_SIZE + ROBUST_STATE_SIZE} or "
            f"{STATE_SIZE + _scheduled.VECTOR_SIZE} + 12 k, got {X.shape}"
        )
    md = 45 if X.shape[1] == STATE_SIZE else STATE_SIZE + 6  # adapter's / strategy's m, d
    extra = {}
    if _is_scheduled_size(X.shape[1]):  # the scheduled strategy's estimate, as simulate logs
        extra = {"arm_stiffness": X[:, STATE_SIZE + 24 : STATE_SIZE + 30]}
    K, T, W = X[:, 24], X[:, 25], X[:, 65]
    return {
        "reference_velocity": X[:, 0:6],
        "reference_acceleration": X[:, 6:12],
        "kinetic_energy": K,
        "tank_energy": T,
        "deficit": X[:, 26],
        "inertia": X[:, md : md + 6],
        "damping": X[:, md + 6 : md + 12],
        "psi": X[:, 63],
        "detected": X[:, 64],
        "port_work": W,
        "passivity_margin": W - ((K + T) - X[:, 72]),
        **extra,
    }


class AdmittanceController:
    """The controller as one mutable object: call :meth:`step` once per period.

    Example (a 1 kHz loop of your own)::

        ctl = AdmittanceController(ControllerParams.from_config(scenario.controller), p0, R0)
        while running:
            F, V, A = read_wrench(), measured_ee_velocity(), measured_ee_acceleration()
            out = ctl.step(F, V, A)
            send_pose_to_ik(out.p_WE, out.R_WE, out.reference_velocity)

    Args:
        params: :class:`ControllerParams`.
        p_WE: initial reference position of E in W [m] (3).
        R_WE: initial reference orientation (3, 3), identity by default.
    """

    def __init__(self, params: ControllerParams, p_WE, R_WE=None):
        self.params = params
        self.state = controller_initial_state(params, p_WE, R_WE)

    @property
    def output(self) -> ControllerOutput:
        """The current tick's values (the diagram's log row for this tick)."""
        return controller_output(self.state)

    def step(
        self, wrench, measured_velocity, measured_acceleration, *, hold=False, X_WE=None
    ) -> ControllerOutput:
        """Advance one period from ``(F_n, ẋ_n, ẍ_n)``; returns the output of tick ``n + 1``.
        ``hold=True`` while a protective stop holds the arm, with the measured pose ``X_WE``
        (4×4 or ``[p, R row by row]``): the reference follows the arm at rest and nothing
        adapts (:func:`controller_step`); the first step without it starts from there."""
        self.state = controller_step(
            self.params, self.state, wrench, measured_velocity, measured_acceleration,
            hold=hold, X_WE=X_WE,
        )  # fmt: skip
        return controller_output(self.state)


__all__ = [
    "AdmittanceController",
    "ControllerOutput",
    "ControllerParams",
    "ControllerState",
    "controller_initial_state",
    "controller_output",
    "controller_step",
    "outputs_from_state_rows",
    "state_from_vector",
    "state_size",
    "state_to_vector",
]
