"""Figures of a run (matplotlib, Agg backend; no display needed)."""

import numpy as np

from drake_admittance.scenario import DOF_NAMES, first_active_dof


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_fig2(
    arrays: dict, scenario, path, *, title: str | None = None, metrics: dict | None = None
) -> None:
    """The paper's Fig. 2 for a run: (a) velocity along the first active DOF with the
    oscillation envelope of all active DOFs, onset and settled marked per stiff window,
    (b) ψ with ε, the detection flag and the inertia; stiff windows shaded (light: the
    0.5 s after the arm relaxes). Written to ``path`` (PNG). ``metrics``: the run's
    :func:`drake_admittance.metrics.compute_metrics` (recomputed when None).

    long: one figure's two panels drawn in order; split, the pieces would only pass the
    axes and the same arrays around."""
    from drake_admittance.metrics import oscillation_envelope, stiff_windows_of_run

    plt = _plt()
    t = arrays["t"]
    active = np.asarray(arrays["active_dofs"], dtype=bool)
    j = first_active_dof(active)
    axis = DOF_NAMES[j]
    unit = "rad/s" if j < 3 else "m/s"
    estimate = "arm_stiffness" in arrays  # the scheduled strategy: (c) the arm, estimated
    rows = 3 if estimate else 2
    fig, axes = plt.subplots(rows, 1, figsize=(10, 6.5 + 2.5 * estimate), sharex=True,
                             constrained_layout=True)  # fmt: skip
    ax1, ax2 = axes[0], axes[1]
    windows = stiff_windows_of_run(arrays, scenario) if t.size else []
    for ax in axes:
        for w in windows:
            ax.axvspan(w["stiff_begin"], w["stiff_end"], color="gold", alpha=0.25, lw=0)
            ax.axvspan(w["stiff_end"], w["end"], color="gold", alpha=0.1, lw=0)
    ax1.plot(t, arrays["ee_velocity"][:, j], lw=0.8, color="k", label="measured ẋ")
    ax1.plot(
        t,
        arrays["reference_velocity"][:, j],
        lw=0.6,
        color="tab:green",
        alpha=0.7,
        label="admittance reference ẋ̄",
    )
    if t.size > 1:
        env = oscillation_envelope(t, arrays["ee_velocity"], active) * 1e-3
        ax1.plot(t, env, lw=0.8, color="tab:red", label="oscillation envelope [m/s]")
    figures = metrics["windows"] if metrics and "windows" in metrics else None
    for w in figures if figures is not None else _window_figures(arrays, scenario):
        if w["onset"] is not None:
            ax1.axvline(w["onset"], color="tab:red", ls=":", lw=0.8)
            stopped = w.get("protective_stop") or w.get("settle_time") is None
            if not w["still_oscillating"] and not stopped:
                ax1.axvline(w["settled"], color="tab:red", ls="--", lw=0.8)
            if w["still_oscillating"]:
                label = "still oscillating"
            elif stopped:  # a protective stop braked the arm first: no settle time
                label = "protective stop"
            else:
                label = f"onset → settled {w['settle_time']:.2f} s"
            ax1.annotate(
                label,
                (w["onset"], 0.92),
                xycoords=("data", "axes fraction"),
                fontsize=7,
                color="tab:red",
            )
    ax1.set_ylabel(f"velocity {axis} [{unit}]")
    lim = np.nanmax(np.abs(arrays["ee_velocity"][:, j])) * 1.3 + 1e-3
    ax1.set_ylim(-lim, lim)
    ax1.legend(loc="upper right", fontsize=8)
    ax1.set_title(
        title
        or f"{scenario.name}: "
        f"{'adaptive' if scenario.controller.adaptation else 'fixed'} admittance "
        "(shaded: human arm stiffening)"
    )
    ax2.plot(t, arrays["psi"], color="m", lw=0.8, label="ψ (eq. 9)")
    ax2.axhline(
        scenario.controller.threshold,
        color="m",
        ls="--",
        lw=0.8,
        label=f"ε = {scenario.controller.threshold:.3g}",
    )
    ax2.plot(
        t,
        arrays["detected"] * scenario.controller.threshold * 1.5,
        color="r",
        lw=0.8,
        label="detected (flag)",
    )
    ax2.set_ylabel("ψ [-]")
    ax2.set_yscale("symlog", linthresh=scenario.controller.threshold)
    ax2.set_xlabel("t [s]")
    ax3 = ax2.twinx()
    ax3.plot(t, arrays["inertia"][:, j], color="tab:blue", lw=1.0, label="inertia m")
    ax3.set_ylabel("inertia [kg]" if j >= 3 else "inertia [kg·m²]", color="tab:blue")
    h1, l1 = ax2.get_legend_handles_labels()
    h2, l2 = ax3.get_legend_handles_labels()
    ax2.legend(h1 + h2, l1 + l2, loc="upper right", fontsize=8)
    if estimate:
        _plot_estimate(axes[2], arrays, j)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _plot_estimate(ax, arrays: dict, j: int) -> None:
    """(c) of :func:`plot_fig2`: the arm's stiffness on DOF ``j`` as scripted and as the
    ``scheduled`` strategy estimated it, beside the inertia it scheduled."""
    t = arrays["t"]
    unit = "N·m/rad" if j < 3 else "N/m"
    ax.plot(t, arrays["human_stiffness"][:, j], color="k", lw=1.0, label="arm K_h (scripted)")
    ax.plot(t, arrays["arm_stiffness"][:, j], color="tab:orange", lw=0.8,
            label="arm K̂_h (estimated)")  # fmt: skip
    top = float(np.nanmax(arrays["human_stiffness"][:, j])) * 1.5 + 1e-9
    ax.set_ylim(-0.1 * top, top)
    ax.set_ylabel(f"arm stiffness [{unit}]")
    ax.set_xlabel("t [s]")
    ax4 = ax.twinx()
    ax4.plot(t, arrays["inertia"][:, j], color="tab:blue", lw=1.0, label="inertia m")
    ax4.set_ylabel("inertia [kg]" if j >= 3 else "inertia [kg·m²]", color="tab:blue")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax4.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, loc="upper right", fontsize=8)


def _window_figures(arrays: dict, scenario) -> list:
    """The run's per-window figures (metrics.json's ``windows``), recomputed from the arrays."""
    from drake_admittance.metrics import compute_metrics

    needed = (
        "t",
        "ee_velocity",
        "detected",
        "inertia",
        "damping",
        "psi",
        "tank_energy",
        "deficit",
        "port_work",
        "passivity_margin",
    )
    if not all(k in arrays for k in needed) or arrays["t"].size == 0:
        return []
    return compute_metrics(arrays, scenario).get("windows", [])
