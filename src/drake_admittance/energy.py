"""Where every joule went: energy accounting of a run from its logged arrays (docs/design.md
§Energy, §Logs).

Two balances, both computed post hoc from the rows a run logs (one row per tick ``t_n``, the
values before that tick's updates), so no extra LeafSystem runs in the 1 kHz loop:

- **Port side** (:func:`port_energy_balance`): the human's work on the admittance port
  ``W_n = Σ_{k<n} h F_k·v_{k+1}``, the controller's storage ``H_n = K_n + T_n`` and the margin
  ``W_n − (H_n − H_0)`` — what :class:`drake_admittance.systems.PassivityMonitor` outputs,
  recomputed from the ``wrench``, ``reference_velocity``, ``kinetic_energy`` and
  ``tank_energy`` rows. :func:`tank_booking` splits the tank's change into the damping income
  and the energy the inertia changes cost, i.e. what the adaptation drew from the tank.
- **Plant side** (:func:`plant_energy_balance`): the MultibodyPlant's kinetic + potential
  energy against the work of the actuation (``tau``), of the human's force on the handle
  (``human_force``), of the joint damping and of the joint-limit constraints, so that
  ``plant_energy − plant_energy[0] = actuation_work + human_work − dissipated_work`` up to the
  discrete integrator's own energy error (``plant_balance_residual``).

Energies and works in J, powers in W, velocities rad/s (joints) or docs/design.md §Conventions
spatial vectors.
"""

from __future__ import annotations

import logging
import math

import numpy as np

logger = logging.getLogger(__name__)

#: Names of the arrays :func:`plant_energy_balance` returns (each (N,), J).
PLANT_BALANCE_ARRAYS = (
    "plant_energy",
    "actuation_work",
    "human_work",
    "dissipated_work",
    "joint_limit_work",
    "plant_balance_residual",
)

#: Distance to a joint's position limit [rad] within which a step's unexplained generalized
#: force on that joint is booked as the joint-limit constraint's (SAP applies it only when
#: the step would cross the limit: within h·|v| ≲ 5 mrad of it at the arm's speeds).
LIMIT_WINDOW_RAD = 0.05


def _cumulative(power: np.ndarray, h: float) -> np.ndarray:
    """``[0, h p_0, h (p_0 + p_1), ...]``: the cumulative work [J] of per-step powers [W]."""
    return np.concatenate([[0.0], np.cumsum(h * power)])


def port_energy_balance(arrays: dict, period: float) -> dict:
    """docs/design.md §Energy from the logged rows: ``{"port_work", "storage", "margin"}`` (each
    (N,), J).

    ``port_work[n] = Σ_{k<n} h wrench[k]·reference_velocity[k+1]`` (the step ``k → k+1`` is
    driven by ``F_k`` and produces ``v_{k+1}``), ``storage = kinetic_energy + tank_energy``,
    ``margin = port_work − (storage − storage[0])``.

    Args:
        arrays: a run's arrays (``wrench``, ``reference_velocity`` (N, 6), ``kinetic_energy``,
            ``tank_energy`` (N,)).
        period: control period ``h`` [s].
    """
    F = np.asarray(arrays["wrench"], dtype=float)
    v = np.asarray(arrays["reference_velocity"], dtype=float)
    W = _cumulative(np.einsum("ij,ij->i", F[:-1], v[1:]), period) if len(F) else np.zeros(0)
    H = np.asarray(arrays["kinetic_energy"], dtype=float) + np.asarray(
        arrays["tank_energy"], dtype=float
    )
    margin = W - (H - H[0]) if H.size else np.zeros(0)
    return {"port_work": W, "storage": H, "margin": margin}


def tank_booking(arrays: dict) -> dict:
    """The tank's bookings per tick (docs/design.md §Tank) from the logged rows.

    Row ``i`` of each output is what the tank's update at ``t_i`` (from ``T_i`` to
    ``T_{i+1}``) books: ``damping_power`` ``P_D = Σ_j d_{i−1,j} v_{i,j}²`` [W] and
    ``inertia_cost`` ``Σ_j ½ (m_{i,j} − m_{i−1,j}) v_{i,j}²`` [J] (> 0 an inertia increase the
    tank pays for, < 0 energy an inertia decrease frees), with ``m_{−1} = m_0``,
    ``d_{−1} = d_0``; ``adaptation_draw`` is the positive part of each DOF's cost, summed
    over DOFs [J] — the energy the adaptation drew from the tank at that tick.

    With ``φ_i = 1`` (``T_i ≤ T̄``) and no floor, ``T_{i+1} − T_i = h P_D − inertia_cost``.

    Args:
        arrays: a run's arrays (``inertia``, ``damping``, ``reference_velocity`` (N, 6)).
    """
    m = np.asarray(arrays["inertia"], dtype=float)
    d = np.asarray(arrays["damping"], dtype=float)
    v = np.asarray(arrays["reference_velocity"], dtype=float)
    n = m.shape[0]
    m_prev = np.vstack([m[:1], m[:-1]]) if n else m
    d_prev = np.vstack([d[:1], d[:-1]]) if n else d
    dK = 0.5 * (m - m_prev) * v * v
    P_D = np.sum(d_prev * v * v, axis=1)
    cost = dK.sum(axis=1)
    draw = np.maximum(dK, 0.0).sum(axis=1)
    return {"damping_power": P_D, "inertia_cost": cost, "adaptation_draw": draw}


#: relative tolerance of :func:`adaptation_budget`'s check against rounding [-]
BUDGET_TOLERANCE = 1e-9


def adaptation_budget(arrays: dict, min_energy: float) -> dict:
    """Eq. (22)'s promise, checked at every tick from the logged ``inertia``,
    ``reference_velocity`` (N, 6) and ``tank_energy`` (N,) alone, for any strategy.

    The increase an adapter decides at tick ``i`` (``m_i → m_{i+1}``) is booked by the tank
    one tick later, at the velocity the admittance then has, so it costs
    ``cost_i = ½ Σ_j (m_{i+1,j} − m_{i,j})⁺ v_{i+1,j}²`` [J]; what tick ``i`` may spend is the
    tank above its floor less the increase of the tick before, which ``T_i`` does not hold
    yet: ``budget_i = T_i − δ − cost_{i−1}`` [J]. The promise is ``cost_i ≤ budget_i`` on
    every tick (an inertia decrease frees energy, but is not counted on). A tick breaks it when
    ``cost_i − budget_i > BUDGET_TOLERANCE (1 + |T_i|)``.

    Args:
        arrays: a run's arrays.
        min_energy: the tank's floor ``δ`` [J] (``controller.min_energy``).

    Returns:
        ``cost`` and ``budget`` (N − 1,) [J], ``violations`` (the number of ticks that break
        the promise) and ``margin_min`` = ``min(budget_i − cost_i)`` over the ticks whose
        inertia rose [J] (None when it never rose).
    """
    m = np.asarray(arrays["inertia"], dtype=float)
    v = np.asarray(arrays["reference_velocity"], dtype=float)
    T = np.asarray(arrays["tank_energy"], dtype=float).reshape(-1)
    if m.shape[0] < 2:
        return {"cost": np.zeros(0), "budget": np.zeros(0), "violations": 0, "margin_min": None}
    rise = np.maximum(m[1:] - m[:-1], 0.0)
    cost = 0.5 * np.sum(rise * v[1:] * v[1:], axis=1)
    budget = T[:-1] - float(min_energy) - np.r_[0.0, cost[:-1]]
    over = cost - budget > BUDGET_TOLERANCE * (1.0 + np.abs(T[:-1]))
    rose = np.any(rise > 0.0, axis=1)
    margin = budget - cost
    return {
        "cost": cost,
        "budget": budget,
        "violations": int(np.sum(over | ~np.isfinite(margin))),
        "margin_min": float(margin[rose].min()) if rose.any() else None,
    }


def adaptation_draw_per_episode(arrays: dict, spans) -> list[float]:
    """Energy [J] the adaptation drew from the tank within each ``(begin, end)`` span [s]
    (``tank_booking(...)["adaptation_draw"]`` summed over the rows with
    ``begin ≤ t ≤ end``), e.g. ``spans = simulation.episode_spans(scenario)``."""
    draw = tank_booking(arrays)["adaptation_draw"]
    t = np.asarray(arrays["t"], dtype=float)
    return [float(draw[(t >= b) & (t <= e)].sum()) for b, e in spans]


def _joint_damping(plant, context) -> np.ndarray:
    """Viscous damping per generalized velocity [N·m·s/rad] from the plant's joints."""
    d = np.zeros(plant.num_velocities())
    for index in plant.GetJointIndices():
        joint = plant.get_joint(index)
        k = joint.num_velocities()
        if k:
            start = joint.velocity_start()
            d[start : start + k] = joint.GetDampingVector(context)
    return d


def _rows(arrays: dict, plant):
    """Validated ``(h, t, q, v, tau, F)`` of a run for ``plant`` (see
    :func:`plant_energy_balance`)."""
    h = float(plant.time_step())
    if not h > 0:
        raise ValueError("plant: must be a discrete MultibodyPlant (time_step > 0)")
    t = np.asarray(arrays["t"], dtype=float)
    q = np.asarray(arrays["q"], dtype=float)
    v = np.asarray(arrays["v"], dtype=float)
    tau = np.asarray(arrays["tau"], dtype=float)
    F = np.asarray(arrays["human_force"], dtype=float)
    N = t.size
    nq, nv = plant.num_positions(), plant.num_velocities()
    for name, x, width in (("q", q, nq), ("v", v, nv), ("tau", tau, nv), ("human_force", F, 6)):
        if x.shape != (N, width):
            raise ValueError(f"{name}: expected shape ({N}, {width}), got {x.shape}")
    if plant.num_actuated_dofs() != nv:
        raise ValueError(
            f"plant: expected one actuator per velocity, got {plant.num_actuated_dofs()} for {nv}"
        )
    if N > 1 and not np.allclose(np.diff(t), h, rtol=0.0, atol=1e-9):
        raise ValueError(f"t: rows must be spaced by the plant's time step {h} s")
    return h, t, q, v, tau, F


def _step_actuation(plant, tau: np.ndarray) -> np.ndarray:
    """(N−1, nv) generalized actuation of the steps ``n → n+1`` from the logged net
    actuation rows: ``tau[n+1]`` with sampled output ports, ``tau[n]`` with live ones."""
    tau_v = tau @ plant.MakeActuationMatrix().T  # actuator → generalized-velocity order
    return tau_v[1:] if plant.has_sampled_output_ports() else tau_v[:-1]


def plant_energy_balance(arrays: dict, plant, *, frame_name: str | None = None) -> dict:
    """The plant-side energy balance of a run, from its ``q``, ``v``, ``tau`` and
    ``human_force`` rows.

    Returns a dict of (N,) arrays [J], one value per row ``n`` (time ``t_n``):

    - ``plant_energy``: ``E_n = KE(q_n, v_n) + PE(q_n)`` (``CalcKineticEnergy`` +
      ``CalcPotentialEnergy``; gravity is the only potential);
    - ``actuation_work``, ``human_work``: cumulative works of the steps ``0 → 1, …, n−1 → n``
      on the plant (0 at row 0);
    - ``dissipated_work``: cumulative energy the joint damping and the joint-limit
      constraints took from the plant;
    - ``joint_limit_work``: the joint-limit constraints' part of it (0 while no joint comes
      within :data:`LIMIT_WINDOW_RAD` of its limit; SAP's limit constraint is compliant and
      dissipative, so it mostly grows);
    - ``plant_balance_residual``: ``E_n − E_0 − (actuation_work + human_work −
      dissipated_work)``.

    **Discretization.** The discrete plant (Drake's SAP solver, no contact) takes the step
    ``n → n+1`` as ``M(q_n)(v_{n+1} − v_n) = h (τ + J_nᵀF_n + g(q_n) − C(q_n, v_n) −
    D v_{n+1})`` (joint damping ``D`` implicit) and ``q_{n+1} = q_n + h v_{n+1}``, where ``τ``
    is the net (effort-clamped) actuation of that step and ``F_n`` the human's wrench held
    over the step, applied at the origin of E's body (``J_n``: that point's spatial-velocity
    Jacobian at ``q_n``, in W). Multiplying by the step's **mid-point velocity**
    ``v̄ = ½ (v_n + v_{n+1})`` makes the kinetic part exact:
    ``½ v_{n+1}ᵀM_n v_{n+1} − ½ v_nᵀM_n v_n = h (…)·v̄``. So each step books

        actuation:  h τ · v̄        human:  h F_n · (J_n v̄)        damping:  h v̄ᵀ D v̄

    and what is left (the residual) is the integrator's energy error: the potential energy
    changes along ``q_{n+1} − q_n = h v_{n+1}`` while the momentum equation integrates
    gravity against ``v̄`` (``h/2 · g·Δv`` per step: an O(h) error that swings with the
    motion instead of drifting, ≤ 2.4 mJ over fig2's 12 s), plus
    the ``M(q_n) → M(q_{n+1})`` and Coriolis terms, which cancel to O(h²) per step;
    :func:`plant_integrator_error` computes that error, and the residual equals it to
    round-off (fig2: residual ≈ 0.09 % of the work, its difference to the integrator's
    error ≈ 1e-13 J). The end-of-step velocity ``v_{n+1}``, natural for the semi-implicit
    step, would leave an extra ``h/2 Σ (τ + JᵀF)·Δv``: about 1.3 % of the work in fig2.
    ``h D v_{n+1}·v̄`` would be the exact damping identity; ``h v̄ᵀDv̄`` differs from it by
    the telescoping ``h/4 D (v_{n+1}² − v_n²)`` and is non-decreasing.

    **Joint limits.** When a joint reaches its position limit (the fixed admittance drives
    joint 4 of the LWR 4+ to +120° in fig2), SAP adds a limit constraint force ``f_c`` to the
    step's momentum equation. It is not logged, so it is recovered as what the equation above
    leaves unexplained on that joint, only at steps where the joint is within
    :data:`LIMIT_WINDOW_RAD` of the limit, and booked as ``h (−f_c)·v̄`` in
    ``joint_limit_work`` (fig2, fixed admittance: 0.65 J, 1.3 % of the work). Anywhere else
    an unexplained force is not booked and shows in the residual.

    **Which row holds which step's inputs.** ``human_force[n]`` is the HumanArm's held
    output at ``t_n``, the force of step ``n → n+1``. ``tau`` is the plant's
    ``net_actuation`` output: with sampled output ports (Drake's default for discrete plants,
    ``plant.has_sampled_output_ports()``) the row at ``t_{n+1}`` reports the actuation the
    step ``n → n+1`` applied, so that step uses ``tau[n+1]``; with live ports it uses
    ``tau[n]``.

    Args:
        arrays: a run's arrays: ``t`` (N,), ``q`` (N, nq), ``v`` (N, nv), ``tau`` (N, nv: the
            plant's net actuation, one actuator per joint in velocity order),
            ``human_force`` (N, 6: the wrench on the handle at E, in W [N·m, N]).
        plant: the run's finalized, discrete MultibodyPlant (or a plant with the same model
            and time step, e.g. ``robot.MakeLwr4PlusPlant(h)``), whose row spacing is its
            ``time_step()``.
        frame_name: the frame whose body the human force acts on, at the body origin
            (default ``robot.EE_FRAME_NAME``, the massless ``handle_E`` link).

    Raises:
        ValueError: a continuous plant, arrays of inconsistent lengths or widths, or rows not
            spaced by the plant's time step.
    """
    from pydrake.multibody.tree import JacobianWrtVariable

    from drake_admittance import robot

    h, t, q, v, tau, F = _rows(arrays, plant)
    N = t.size
    nv = plant.num_velocities()
    context = plant.CreateDefaultContext()
    body_frame = plant.GetFrameByName(frame_name or robot.EE_FRAME_NAME).body().body_frame()
    W = plant.world_frame()
    D = _joint_damping(plant, context)
    energy = np.empty(N)
    J = np.empty((N, 6, nv))
    for n in range(N):
        plant.SetPositions(context, q[n])
        plant.SetVelocities(context, v[n])
        energy[n] = plant.CalcKineticEnergy(context) + plant.CalcPotentialEnergy(context)
        J[n] = plant.CalcJacobianSpatialVelocity(
            context, JacobianWrtVariable.kV, body_frame, np.zeros(3), W, W
        )
    if N < 2:
        out = {k: np.zeros(N) for k in PLANT_BALANCE_ARRAYS}
        out["plant_energy"] = energy
        return out
    tau_step = _step_actuation(plant, tau)
    v_mid = 0.5 * (v[:-1] + v[1:])
    V_mid = np.einsum("nij,nj->ni", J[:-1], v_mid)  # V_WE of the step, at q_n [rad/s, m/s]
    W_act = _cumulative(np.einsum("ij,ij->i", tau_step, v_mid), h)
    W_human = _cumulative(np.einsum("ij,ij->i", F[:-1], V_mid), h)
    W_damp = _cumulative(np.sum(D * v_mid * v_mid, axis=1), h)
    f_limit = _joint_limit_forces(plant, context, q, v, tau_step, F, J, D)
    W_limit = _cumulative(0.0 - np.einsum("ij,ij->i", f_limit, v_mid), h)
    W_diss = W_damp + W_limit
    residual = energy - energy[0] - (W_act + W_human - W_diss)
    return {
        "plant_energy": energy,
        "actuation_work": W_act,
        "human_work": W_human,
        "dissipated_work": W_diss,
        "joint_limit_work": W_limit,
        "plant_balance_residual": residual,
    }


def _joint_limit_forces(plant, context, q, v, tau_step, F, J, D) -> np.ndarray:
    """(N−1, nv) generalized joint-limit constraint forces [N·m] of each step: on a joint
    within :data:`LIMIT_WINDOW_RAD` of a position limit at ``q_n`` or ``q_{n+1}``, what the
    step's momentum equation leaves unexplained,
    ``M_n (v_{n+1} − v_n)/h − (τ + J_nᵀF_n + g_n − C_n − D v_{n+1})``; 0 elsewhere."""
    h = float(plant.time_step())
    out = np.zeros((q.shape[0] - 1, v.shape[1]))
    if plant.num_positions() != plant.num_velocities():
        return out  # q and v indices differ (e.g. a free body): no per-joint window
    lo, hi = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    with np.errstate(invalid="ignore"):
        dist = np.minimum(q - lo, hi - q)  # [rad], inf for unlimited joints
    near_joint = np.minimum(dist[:-1], dist[1:]) < LIMIT_WINDOW_RAD
    for n in np.flatnonzero(near_joint.any(axis=1)):
        plant.SetPositions(context, q[n])
        plant.SetVelocities(context, v[n])
        M = plant.CalcMassMatrix(context)
        rhs = (
            tau_step[n]
            + J[n].T @ F[n]
            + plant.CalcGravityGeneralizedForces(context)
            - plant.CalcBiasTerm(context)
            - D * v[n + 1]
        )
        f = M @ (v[n + 1] - v[n]) / h - rhs
        out[n] = np.where(near_joint[n], f, 0.0)
    return out


def plant_integrator_error(arrays: dict, plant) -> np.ndarray:
    """The discrete integrator's cumulative energy error [J] (N,), the term
    :func:`plant_energy_balance`'s residual should equal when nothing else acts on the plant.

    Per step ``n → n+1`` (see :func:`plant_energy_balance` for the step's equations; ``v̄``
    the mid-point velocity, ``g`` the generalized gravity force, ``C`` the bias term):

        (PE(q_{n+1}) − PE(q_n) + h g(q_n)·v̄)                 potential along h v_{n+1} vs h v̄
        + (½ v_{n+1}ᵀ(M(q_{n+1}) − M(q_n)) v_{n+1} − h C(q_n, v_n)·v̄)   mass-matrix change
        + h (v̄ − v_{n+1})ᵀ D v̄                              implicit vs mid-point damping

    Where ``plant_balance_residual − plant_integrator_error`` is not at round-off level,
    something the balance does not book acted on the plant (a joint-limit or contact
    constraint, a force applied elsewhere) or a row convention is off. Evaluates ``M``, ``C``
    and ``g`` per row: about twice the cost of :func:`plant_energy_balance`.

    Args:
        arrays, plant: as for :func:`plant_energy_balance` (only ``t``, ``q``, ``v`` used,
            the others validated).
    """
    h, t, q, v, _, _ = _rows(arrays, plant)
    N = t.size
    if N < 2:
        return np.zeros(N)
    context = plant.CreateDefaultContext()
    D = _joint_damping(plant, context)
    PE = np.empty(N)
    KE_prev_mass = np.empty(N - 1)  # ½ v_{n+1}ᵀ M(q_n) v_{n+1}
    KE = np.empty(N)
    gv = np.empty(N - 1)
    Cv = np.empty(N - 1)
    v_mid = 0.5 * (v[:-1] + v[1:])
    for n in range(N):
        plant.SetPositions(context, q[n])
        plant.SetVelocities(context, v[n])
        PE[n] = plant.CalcPotentialEnergy(context)
        KE[n] = plant.CalcKineticEnergy(context)
        if n < N - 1:
            M = plant.CalcMassMatrix(context)
            KE_prev_mass[n] = 0.5 * v[n + 1] @ M @ v[n + 1]
            gv[n] = plant.CalcGravityGeneralizedForces(context) @ v_mid[n]
            Cv[n] = plant.CalcBiasTerm(context) @ v_mid[n]
    step = (
        (PE[1:] - PE[:-1] + h * gv)
        + (KE[1:] - KE_prev_mass - h * Cv)
        + h * np.sum((v_mid - v[1:]) * D * v_mid, axis=1)
    )
    return np.concatenate([[0.0], np.cumsum(step)])


def plant_balance_metrics(arrays: dict) -> dict:
    """Figures of the plant balance [J]: ``plant_balance_residual_max_J`` (max |residual|),
    ``plant_work_scale_J`` (the largest |cumulative work| or |energy change| of the run:
    max over rows of ``|ΔE|, |actuation_work|, |human_work|, dissipated_work``) and
    ``plant_balance_relative`` (their ratio; None when the scale is 0), and
    ``plant_joint_limit_work_J`` (the energy the joint-limit constraints took over the run)."""
    r = np.asarray(arrays["plant_balance_residual"], dtype=float)
    if r.size == 0:
        return {
            "plant_balance_residual_max_J": 0.0,
            "plant_work_scale_J": 0.0,
            "plant_balance_relative": None,
            "plant_joint_limit_work_J": 0.0,
        }
    E = np.asarray(arrays["plant_energy"], dtype=float)
    scale = max(
        float(np.max(np.abs(E - E[0]))),
        float(np.max(np.abs(arrays["actuation_work"]))),
        float(np.max(np.abs(arrays["human_work"]))),
        float(np.max(np.abs(arrays["dissipated_work"]))),
    )
    res = float(np.max(np.abs(r)))
    rel = res / scale if scale > 0 and math.isfinite(scale) else None
    return {
        "plant_balance_residual_max_J": res,
        "plant_work_scale_J": scale,
        "plant_balance_relative": rel,
        "plant_joint_limit_work_J": float(arrays["joint_limit_work"][-1])
        if "joint_limit_work" in arrays
        else 0.0,
    }


__all__ = [
    "PLANT_BALANCE_ARRAYS",
    "port_energy_balance",
    "tank_booking",
    "adaptation_draw_per_episode",
    "plant_energy_balance",
    "plant_integrator_error",
    "plant_balance_metrics",
]
