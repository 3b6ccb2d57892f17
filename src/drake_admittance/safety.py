"""The physical side of a run: could a real arm have done it? Pure numpy, from the log arrays.

The passivity monitor watches the admittance port only: a run whose plant blows up (a joint
chattering at 2000 rad/s, the hand model pushing 2000 N·m) can keep that port passive and
the tank deficit-free. These checks look at the plant instead (see docs/safety.md):

- joint velocities against the URDF velocity limits (``max |q̇_i| / q̇_max,i`` per joint);
- joint torques against the effort limits (the plant clamps the actuation there, so a ratio
  of 1 means saturated; the longest saturation is reported);
- the plant's energy balance residual relative to its work scale
  (:func:`drake_admittance.energy.plant_balance_metrics`): a run that breaks the discrete
  plant's energy bookkeeping is numerically broken, whatever else it shows;
- every plant array finite.

``physically_plausible`` is True only when every check passes. :func:`safety_metrics` adds
the protective stop's time and reason from the logged ``protective_stop`` code
(:mod:`drake_admittance.core.protective_stop`). Velocities in rad/s, torques in N·m, forces
in N, times in s.
"""

from __future__ import annotations

import logging
import math

import numpy as np

from drake_admittance.core._validate import DOF_NAMES
from drake_admittance.core.protective_stop import STOP_REASONS, TORQUE_LIMIT, VELOCITY_LIMIT
from drake_admittance.energy import plant_balance_metrics

logger = logging.getLogger(__name__)

#: Largest plant balance residual, as a fraction of the run's work scale, a plausible run may
#: leave (the discrete integrator's own error is ≈ 0.1 % in fig2; a blown-up plant leaves
#: tens of %).
BALANCE_TOLERANCE = 0.01

#: ``|τ| / limit`` at or above which a joint counts as saturated [-].
SATURATION_FRACTION = 0.99


def _limits(velocity_limits, torque_limits):
    if velocity_limits is None or torque_limits is None:
        from drake_admittance import robot

        velocity_limits = robot.QDOT_LIMIT_RAD_S if velocity_limits is None else velocity_limits
        torque_limits = robot.TAU_LIMIT_NM if torque_limits is None else torque_limits
    return np.asarray(velocity_limits, dtype=float), np.asarray(torque_limits, dtype=float)


def _longest_run(mask: np.ndarray) -> int:
    """Length of the longest run of True in a 1-D boolean array."""
    if not mask.any():
        return 0
    edges = np.flatnonzero(np.diff(np.r_[0, mask.astype(np.int8), 0]))
    return int(np.max(edges[1::2] - edges[::2]))


def physical_metrics(
    arrays: dict,
    velocity_limits=None,
    torque_limits=None,
    *,
    period: float | None = None,
    balance_tolerance: float = BALANCE_TOLERANCE,
) -> dict:
    """The plant-side figures of a run (JSON-serialisable).

    Returns ``joint_velocity_ratio`` (per joint ``max_n |v_n,i| / q̇_max,i``),
    ``max_joint_velocity_ratio``, ``max_joint_velocity_rad_s`` (per joint),
    ``joint_torque_ratio`` (per joint ``max |τ_i| / τ_max,i``), ``longest_torque_saturation_s``
    (the longest stretch any joint spent at ≥ :data:`SATURATION_FRACTION` of its limit),
    ``max_human_force_N`` / ``max_human_torque_Nm`` (the hand model's largest translational /
    rotational component), ``plant_balance_relative`` (None without the balance arrays),
    ``finite``, ``physically_plausible`` and ``implausible`` (the failed checks, in words),
    ``unchecked`` (``v`` / ``tau`` when the log lacks them: those checks are skipped).

    Args:
        arrays: a run's arrays: ``v`` (N, n) [rad/s], ``tau`` (N, n) [N·m]; optional
            ``human_force`` (N, 6), ``t`` (N,) and the plant balance arrays of
            :func:`drake_admittance.energy.plant_energy_balance`.
        velocity_limits, torque_limits: (n,) [rad/s], [N·m]; default the LWR 4+ URDF's.
        period: row spacing [s] (default from ``t``, else 1 ms).
        balance_tolerance: largest plausible ``plant_balance_relative``.
    """
    vl, tl = _limits(velocity_limits, torque_limits)
    missing = [k for k in ("v", "tau") if k not in arrays]  # e.g. a log without the plant
    v = np.asarray(arrays["v"] if "v" in arrays else np.zeros((0, vl.size)), dtype=float)
    tau = np.asarray(arrays["tau"] if "tau" in arrays else np.zeros((0, tl.size)), dtype=float)
    if period is None:
        t = np.asarray(arrays.get("t", []), dtype=float)
        period = float(t[1] - t[0]) if t.size > 1 else 1e-3
    finite = bool(np.isfinite(v).all() and np.isfinite(tau).all())
    if "q" in arrays:
        finite = finite and bool(np.isfinite(np.asarray(arrays["q"], dtype=float)).all())
    with np.errstate(invalid="ignore"):
        v_max = np.nanmax(np.abs(v), axis=0) if v.size else np.zeros(vl.size)
        tau_max = np.nanmax(np.abs(tau), axis=0) if tau.size else np.zeros(tl.size)
        saturated = np.abs(tau) >= SATURATION_FRACTION * tl
    v_ratio = v_max / vl
    tau_ratio = tau_max / tl
    longest = max((_longest_run(saturated[:, i]) for i in range(tl.size)), default=0)
    out = {
        "joint_velocity_ratio": [float(x) for x in v_ratio],
        "max_joint_velocity_ratio": float(np.max(v_ratio)) if v_ratio.size else 0.0,
        "max_joint_velocity_rad_s": [float(x) for x in v_max],
        "joint_torque_ratio": [float(x) for x in tau_ratio],
        "longest_torque_saturation_s": longest * float(period),
    }
    if "human_force" in arrays and np.size(arrays["human_force"]):
        F = np.abs(np.asarray(arrays["human_force"], dtype=float))
        out["max_human_torque_Nm"] = float(np.nanmax(F[:, :3]))
        out["max_human_force_N"] = float(np.nanmax(F[:, 3:]))
    rel = None
    if "plant_balance_residual" in arrays:
        rel = plant_balance_metrics(arrays)["plant_balance_relative"]
    out["plant_balance_relative"] = rel
    out["finite"] = finite
    failed = []
    if not finite:
        failed.append("non-finite plant state or torque")
    worst = int(np.argmax(v_ratio)) if v_ratio.size else 0
    if v_ratio.size and not v_ratio[worst] <= 1.0:
        failed.append(
            f"joint {worst + 1} velocity {v_max[worst]:.3g} rad/s over its limit "
            f"{vl[worst]:.3g} rad/s ({v_ratio[worst]:.3g}×)"
        )
    if rel is not None and not (math.isfinite(rel) and rel <= balance_tolerance):
        failed.append(
            f"plant energy balance residual {100 * rel:.3g} % of the work scale "
            f"(> {100 * balance_tolerance:.3g} %)"
        )
    out["physically_plausible"] = not failed
    out["implausible"] = failed
    out["unchecked"] = missing  # arrays the log lacks: their checks were not made
    return out


def explicit_coupling_ratio(plant, q, damping, period: float, frame_name=None) -> np.ndarray:
    """``h D_h μ`` per DOF (6,) [-]: how close the hand's explicitly computed damping comes to
    its stability bound 2 on ``plant`` at joint positions ``q`` [rad] (docs/safety.md).

    ``μ`` is the diagonal of the mobility ``J (M + h B)⁻¹ Jᵀ`` at E (``B`` the joint damping,
    which the discrete plant treats implicitly), ``damping`` the hand's ``D_h`` (6,)
    [N·m·s/rad, N·s/m], ``period`` the step ``h`` [s]. Above 2 the coupling flips the sign of
    the relative velocity every step and grows it; above about 1 it rings.
    """
    from pydrake.multibody.tree import JacobianWrtVariable

    from drake_admittance import robot

    ctx = plant.CreateDefaultContext()
    plant.SetPositions(ctx, np.asarray(q, dtype=float))
    M = plant.CalcMassMatrix(ctx)
    for index in plant.GetJointIndices():  # the implicit joint damping h·b on the diagonal
        joint = plant.get_joint(index)
        if joint.num_velocities():
            k = joint.velocity_start()
            M[k : k + joint.num_velocities(), k : k + joint.num_velocities()] += period * np.diag(
                joint.GetDampingVector(ctx)
            )
    E = plant.GetFrameByName(frame_name or robot.EE_FRAME_NAME)
    W = plant.world_frame()
    J = plant.CalcJacobianSpatialVelocity(ctx, JacobianWrtVariable.kV, E, np.zeros(3), W, W)
    mobility = np.diag(J @ np.linalg.solve(M, J.T))
    return float(period) * np.asarray(damping, dtype=float) * mobility


def protective_stop_event(
    arrays: dict, scenario=None, velocity_limits=None, torque_limits=None
) -> dict:
    """``{"protective_stop_time", "protective_stop_reason"}`` from the logged per-tick code
    ``protective_stop`` (0 running, 1 velocity, 2 torque; see
    :mod:`drake_admittance.core.protective_stop`); both None when the run did not stop or
    has no such log.

    The time [s] is that of the measurement that tripped: the first row with a non-zero code
    (the discrete plant's outputs hold ``t_{n+1}`` when the stop's update at ``t_n`` runs, so
    the velocity it trips on is logged in the same row as the latched code; the brake acts
    from that row on). The reason names the limit and the joint, found by replaying the
    core's step on the logged rows ``n − 1, n`` with the scenario's margins (default ones
    without a scenario), e.g. ``"joint velocity limit (joint 4: |q̇| = 2.01 rad/s,
    extrapolated 2.14 rad/s, limit 2.23 rad/s)"``.
    """
    from drake_admittance.core import protective_stop as core

    code = np.asarray(arrays.get("protective_stop", []))
    hits = np.flatnonzero(code != 0)
    if not hits.size:
        return {"protective_stop_time": None, "protective_stop_reason": None}
    n = int(hits[0])
    t = np.asarray(arrays["t"], dtype=float)
    vl, tl = _limits(velocity_limits, torque_limits)
    c = int(code[n])
    reason = STOP_REASONS.get(c, f"code {c}")
    if "v" not in arrays or "tau" not in arrays:
        return {"protective_stop_time": float(t[n]), "protective_stop_reason": reason}
    kw = {}
    if scenario is not None:
        r = scenario.robot
        kw = {
            "velocity_fraction": r.stop_velocity_fraction,
            "torque_fraction": r.stop_torque_fraction,
            "torque_ticks": r.stop_torque_ticks,
        }
    params = core.ProtectiveStopParams(vl, tl, **kw)
    V = np.asarray(arrays["v"], dtype=float)
    tau = np.asarray(arrays["tau"], dtype=float)
    q = np.asarray(arrays["q"], dtype=float) if "q" in arrays else np.zeros_like(V)
    state = core.stop_initial_state(vl.size)
    first = max(n - params.torque_ticks, 0)  # enough rows to rebuild the saturation count
    for i in range(first, n + 1):
        state = core.stop_step(params, state, t[i], q[i], V[i], tau[i])
    j = state.joint if state.code != core.RUNNING else -1
    if j >= 0 and c == VELOCITY_LIMIT:
        pred = V[n, j] + params.lookahead_ticks * (V[n, j] - V[n - 1, j]) if n > 0 else V[n, j]
        reason += f" (joint {j + 1}: |q̇| = {abs(V[n, j]):.3g} rad/s"
        if abs(pred) > abs(V[n, j]):
            reason += f", extrapolated {abs(pred):.3g} rad/s"
        reason += f", limit {vl[j]:.3g} rad/s)"
    elif j >= 0 and c == TORQUE_LIMIT:
        reason += f" (joint {j + 1}: |τ| = {abs(tau[n, j]):.3g} N·m, limit {tl[j]:.3g} N·m)"
    return {"protective_stop_time": float(t[n]), "protective_stop_reason": reason}


def warn_if_hand_coupling_unstable(plant, scenario) -> np.ndarray:
    """Log a warning when the scenario's largest hand damping (relaxed or stiff) reaches
    ``h D_h μ ≥ 1`` on some DOF at the start pose (:func:`explicit_coupling_ratio`); returns
    the ratios (6,). The run still goes ahead: the protective stop and
    :func:`physical_metrics` will show what happens."""
    hp = scenario.human
    D = np.maximum(np.asarray(hp.relaxed_damping), np.asarray(hp.stiff_damping))
    ratio = explicit_coupling_ratio(
        plant, scenario.robot.initial_positions, D, scenario.robot.time_step
    )
    bad = np.flatnonzero(ratio >= 1.0)
    if bad.size:
        logger.warning(
            "%s: the hand's damping is explicit-unstable or ringing at h = %g s: h·D_h·μ = %s "
            "(stable below 2; raise human.hand_inertia/hand_mass or lower the damping; "
            "docs/safety.md)",
            scenario.name,
            scenario.robot.time_step,
            ", ".join(f"{DOF_NAMES[k]} {ratio[k]:.2f}" for k in bad),
        )
    return ratio


def safety_metrics(arrays: dict, scenario=None) -> dict:
    """What :func:`drake_admittance.metrics.compute_metrics` adds: ``physical``
    (:func:`physical_metrics`), ``physically_plausible`` (copied to the top level),
    ``protective_stop_time`` [s] and ``protective_stop_reason`` (:func:`protective_stop_event`).
    ``scenario`` gives the row period. A log without the plant's arrays (``v``, ``tau``; e.g.
    a controller-only log) has ``physical`` and ``physically_plausible`` None: not checked."""
    if "v" not in arrays or "tau" not in arrays:
        return {
            "physical": None,
            "physically_plausible": None,
            **protective_stop_event(arrays, scenario),
        }
    period = scenario.controller.period if scenario is not None else None
    phys = physical_metrics(arrays, period=period)
    return {
        "physical": phys,
        "physically_plausible": phys["physically_plausible"],
        **protective_stop_event(arrays, scenario),
    }


__all__ = [
    "BALANCE_TOLERANCE",
    "explicit_coupling_ratio",
    "SATURATION_FRACTION",
    "physical_metrics",
    "protective_stop_event",
    "safety_metrics",
    "warn_if_hand_coupling_unstable",
]
