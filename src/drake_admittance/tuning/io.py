"""Reading tuning logs (``run.npz`` or a ``t,psi`` CSV, optionally a time window of them) and
drawing the tuning plot.  No pydrake; matplotlib is imported only by :func:`plot_tuning`."""

from __future__ import annotations

import math
import pathlib
import zipfile

import numpy as np

from drake_admittance.errors import InputError


def _load_npz(path: pathlib.Path):
    try:
        with np.load(path, allow_pickle=False) as data:
            names = set(data.files)
            if "psi" not in names:
                found = ", ".join(sorted(names)) or "none"
                raise InputError(f"{path}: no array 'psi' in the npz (found: {found})")
            psi = np.asarray(data["psi"])
            t = np.asarray(data["t"]) if "t" in names else None
            start = np.asarray(data["tuning_start"]) if "tuning_start" in names else None
            moved = _moved(data, names, psi.shape)
            motion = _motion(data, names, psi.shape)
    except InputError:
        raise
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as e:
        raise InputError(f"{path}: not a readable .npz file ({type(e).__name__}: {e})") from None
    if start is not None:
        if start.size != 1 or not np.issubdtype(start.dtype, np.number):
            raise InputError(f"{path}: 'tuning_start' must be a number of seconds")
        start = float(start.reshape(()))
        if not math.isfinite(start):
            raise InputError(f"{path}: 'tuning_start' is not finite")
    return t, psi, start, moved, motion


def _motion(data, names, shape) -> dict:
    """``stop_t``, the log time [s] of the run's first ``protective_stop`` tick, and
    ``envelope``, the oscillation envelope [mm/s] (N,) of its ``ee_velocity`` on its
    ``active_dofs`` (:mod:`drake_admittance.envelope`); None for what the log lacks (not a
    run.npz of ours) or, for ``stop_t``, when the stop never tripped."""
    out = {"stop_t": None, "envelope": None}
    if {"protective_stop", "t"} <= names:  # a stop anywhere in the run: the loop was unstable
        x, t = np.asarray(data["protective_stop"]), np.asarray(data["t"])
        if x.shape[:1] == shape == t.shape and np.issubdtype(x.dtype, np.number):
            stop = (x.reshape(shape[0], -1) > 0.5).any(axis=1)
            out["stop_t"] = float(t[np.argmax(stop)]) if stop.any() else None
    if {"ee_velocity", "active_dofs", "t"} <= names:
        v, act, t = (np.asarray(data[k]) for k in ("ee_velocity", "active_dofs", "t"))
        if v.shape == (shape[0], 6) and act.size == 6 and t.shape == shape and t.size > 1:
            from drake_admittance.envelope import oscillation_envelope

            out["envelope"] = oscillation_envelope(t, v, act.reshape(6).astype(bool))
    return out


def _moved(data, names, shape) -> np.ndarray | None:
    """Per sample: the admittance's M or D differs from the log's first row (the nominal
    m(0), d(0)), i.e. something adapted during the run; None when the log has no such rows."""
    moved = None
    for key in ("inertia", "damping"):
        if key not in names:
            continue
        x = np.asarray(data[key])
        if x.ndim != 2 or x.shape[:1] != shape or not np.issubdtype(x.dtype, np.number):
            continue  # not a run.npz of ours: nothing to say
        m = np.any(x != x[:1], axis=1)
        moved = m if moved is None else moved | m
    return moved


def _load_csv(path: pathlib.Path):
    try:
        with open(path, encoding="utf-8") as f:
            header = f.readline()
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text CSV file") from None
    cols = [c.strip().strip('"').strip("'").lower() for c in header.strip().split(",")]
    if "psi" not in cols:
        raise InputError(
            f"{path}: the CSV header must hold the columns 't,psi' (found: {header.strip()!r})"
        )
    use = [cols.index("psi")] + ([cols.index("t")] if "t" in cols else [])
    try:
        data = np.loadtxt(path, delimiter=",", skiprows=1, usecols=use, ndmin=2, dtype=np.float64)
    except (ValueError, IndexError) as e:
        msg = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise InputError(f"{path}: malformed CSV ({msg})") from None
    psi = data[:, 0]
    t = data[:, 1] if len(use) > 1 else None
    return t, psi, None, None


def load_log(
    path,
    sample_period: float | None = None,
    start: float | None = None,
    end: float | None = None,
) -> dict:
    """Samples of a ``run.npz`` or ``t,psi`` CSV log, ready for ``tune_threshold``.

    Returns a dict: ``psi`` (the samples used), ``t`` (their log times, s), ``sample_period``
    [s], ``t_first`` (log time of the first sample used, s; 0 without ``t``), ``n_dropped``
    (samples before the npz's ``tuning_start``), ``n_outside_window`` and ``n_adapted`` (used
    samples whose logged inertia or damping is not the log's first row, i.e. something adapted
    M, D: a calibration run holds m(0), d(0); None when the log has no ``inertia``/``damping``).
    ``start`` and ``end`` [s, log time] keep only the samples with ``start ≤ t < end``
    (``t = index · sample_period`` for a log without ``t``), on top of ``tuning_start``.  Raises
    :class:`~drake_admittance.errors.InputError` with a one-line message on a missing or
    unreadable file, missing ``psi``/``t``, mismatched lengths, an unusable time base, a
    window with ``end ≤ start`` or no samples in it.

    Of a run.npz it also says whether the loop it records was guiding calmly (see
    :func:`calm_guiding_reasons`): ``protective_stop_t`` (log time [s] of the first tick with
    the protective stop tripped, anywhere in the run; None if none or not logged),
    ``envelope_max_mm_s`` and ``envelope_max_t`` (the oscillation envelope's peak over the
    samples used and its log time [s]; None without ``ee_velocity``/``active_dofs``).
    """
    for name, v in (("--start", start), ("--end", end)):
        if v is not None and not math.isfinite(v):
            raise InputError(f"{name} must be a finite time in seconds, got {v}")
    if start is not None and end is not None and not end > start:
        raise InputError(f"--end ({end:g} s) must be greater than --start ({start:g} s)")
    path = pathlib.Path(path)
    if not path.exists():
        raise InputError(f"{path}: no such file")
    if not path.is_file():
        raise InputError(f"{path}: not a file")
    if path.suffix.lower() == ".npz":
        t, psi, tstart, moved, motion = _load_npz(path)
    else:
        (t, psi, tstart, moved), motion = _load_csv(path), None
    stop_t, envelope = (None, None) if motion is None else (motion["stop_t"], motion["envelope"])
    if psi.ndim != 1:
        raise InputError(f"{path}: 'psi' must be 1-D, got shape {psi.shape}")
    if not np.issubdtype(psi.dtype, np.number) or np.issubdtype(psi.dtype, np.complexfloating):
        raise InputError(f"{path}: 'psi' must be real numbers, got dtype {psi.dtype}")
    psi = psi.astype(np.float64, copy=False)
    if t is None:
        if sample_period is None:
            raise InputError(f"{path}: no time column/array 't'; give --sample-period")
        if tstart is not None:
            raise InputError(f"{path}: 'tuning_start' needs the time array 't'")
        t = np.arange(psi.size) * float(sample_period)
    if t.ndim != 1 or t.shape != psi.shape:
        raise InputError(f"{path}: 't' has shape {t.shape} but 'psi' has shape {psi.shape}")
    if not np.issubdtype(t.dtype, np.number) or np.issubdtype(t.dtype, np.complexfloating):
        raise InputError(f"{path}: 't' must be real numbers, got dtype {t.dtype}")
    t = t.astype(np.float64, copy=False)
    if not np.all(np.isfinite(t)):
        raise InputError(f"{path}: 't' holds non-finite values")
    n_dropped = n_outside = 0
    if tstart is not None:
        keep = t >= tstart - 1e-12
        n_dropped = int(psi.size - np.count_nonzero(keep))
        t, psi, moved, envelope = _rows(keep, t, psi, moved, envelope)
    if t.size == 0:
        raise InputError(f"{path}: no samples at t >= tuning_start = {tstart:g} s")
    if start is not None or end is not None:
        t_lo, t_hi = float(t[0]), float(t[-1])
        keep = np.ones(t.size, dtype=bool)
        if start is not None:
            keep &= t >= start - 1e-9
        if end is not None:
            keep &= t < end - 1e-9
        if not keep.any():
            lo = "-inf" if start is None else f"{start:g}"
            hi = "inf" if end is None else f"{end:g}"
            raise InputError(
                f"--start/--end: the window [{lo}, {hi}) s holds no samples of {path}"
                f" (its usable samples span t = {t_lo:g} .. {t_hi:g} s)"
            )
        n_outside = int(t.size - np.count_nonzero(keep))
        t, psi, moved, envelope = _rows(keep, t, psi, moved, envelope)
    info = {"psi": psi, "t": t, "t_first": float(t[0]), "n_dropped": n_dropped}
    info["n_outside_window"] = n_outside
    # samples whose M or D was not the nominal (None: the log does not say)
    info["n_adapted"] = None if moved is None else int(np.count_nonzero(moved))
    info.update(_calm_info(stop_t, envelope, t))
    if sample_period is not None:
        return {**info, "sample_period": float(sample_period)}
    if t.size < 2:
        raise InputError(f"{path}: need at least two samples to infer the sample period")
    dt = float(np.median(np.diff(t)))
    if not dt > 0:
        raise InputError(f"{path}: cannot infer a positive sample period from 't' (got {dt})")
    return {**info, "sample_period": dt}


def _rows(keep: np.ndarray, *arrays):
    """Each per-sample array at the ``keep`` rows (None stays None)."""
    return tuple(None if a is None else a[keep] for a in arrays)


def _calm_info(stop_t, envelope, t) -> dict:
    """What says whether the loop guided calmly: the protective stop's time [s] and the
    envelope's peak [mm/s] over the samples used, with its log time [s] (None: not logged)."""
    if envelope is None or not envelope.size:
        return {"protective_stop_t": stop_t, "envelope_max_mm_s": None, "envelope_max_t": None}
    k = int(np.argmax(envelope))
    peak = {"envelope_max_mm_s": float(envelope[k]), "envelope_max_t": float(t[k])}
    return {"protective_stop_t": stop_t, **peak}


def calm_guiding_reasons(log: dict) -> tuple[str, ...]:
    """Why a log from :func:`load_log` is not relaxed guiding of a stable loop, one line each
    (empty when it is, or when the log does not say): ε is a quantile of ψ while the loop is
    stable at m(0), d(0), and ψ of a loop that oscillated, or was braked by its protective stop,
    is no sample of that. A protective stop anywhere in the run counts (ψ after it is the
    braked robot's); the oscillation envelope above
    :data:`~drake_admittance.envelope.OSCILLATION_ONSET_MM_S` on a sample used counts."""
    from drake_admittance.envelope import OSCILLATION_ONSET_MM_S as ONSET

    fix = (
        "the nominal admittance m(0), d(0) is unstable with this arm: raise"
        " controller.nominal_inertia (keeping d(0)/m(0)) and record the calibration run again"
    )
    out = []
    if log.get("protective_stop_t") is not None:
        out.append(f"the protective stop tripped at t = {log['protective_stop_t']:g} s: {fix}")
    peak = log.get("envelope_max_mm_s")
    if peak is not None and peak > ONSET:
        out.append(
            f"the EE velocity oscillated: envelope {peak:.3g} mm/s at t ="
            f" {log['envelope_max_t']:g} s (above {ONSET:g} mm/s): {fix}"
        )
    return tuple(out)


# -----------------------------------------------------------------------------------------
# plot
# -----------------------------------------------------------------------------------------


def plot_tuning(psi: np.ndarray, result, path) -> None:
    """Histogram of ψ (log-spaced bins, log x) with the model fits, the fences and each ε.

    The y axis is the density per unit of ln ψ, in which the fit of eq. 11 is N(μ, σ²); the
    tail model's density ``ψ ζ f_GPD(ψ − u)`` is drawn above its threshold u.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from drake_admittance.tuning.models import _gpd_sf

    fig = Figure(figsize=(7.5, 4.5), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    eps_all = [f.epsilon for f in result.fits] or [result.epsilon]
    lo = float(psi.min())
    hi = float(max(psi.max(), *eps_all, result.upper_fence))
    if hi <= lo * (1 + 1e-12):
        lo, hi = lo / 1.5, hi * 1.5
    # density per unit of ln ψ, so that the lognormal fit is a Gaussian bell on the log axis
    edges = np.geomspace(lo, hi, 81)
    counts, _ = np.histogram(psi, bins=edges)
    ax.stairs(
        counts / (psi.size * np.diff(np.log(edges))),
        edges,
        fill=True,
        color="0.75",
        label=f"ψ, N = {psi.size}",
    )
    if result.sigma > 0:
        x = np.geomspace(lo, hi, 400)
        s, mu = result.sigma, result.mu
        pdf = np.exp(-((np.log(x) - mu) ** 2) / (2 * s * s)) / (s * math.sqrt(2 * math.pi))
        ax.plot(x, pdf, "C0", label=f"lognormal fit (μ = {mu:.3g}, σ = {s:.3g})")
    colors = {"tail": "C3", "lognormal": "C0"}
    for f in result.fits:
        if f.model == "tail":
            p = f.params
            x = np.geomspace(p["u"], hi, 300)
            zeta = p["n_exceedances"] / psi.size
            # density of ln ψ: ψ · ζ · f(ψ − u), f = −d sf / dx (numerically, on the grid)
            sf = zeta * _gpd_sf(x - p["u"], p["xi"], p["scale"])
            dens = -np.gradient(sf, np.log(x))
            ax.plot(x, dens, "C3", label=f"tail fit above u = {p['u']:.3g} (ξ = {p['xi']:.2f})")
        style = "-" if f.model == result.model else ":"
        ax.axvline(
            f.epsilon,
            color=colors.get(f.model, "k"),
            lw=2,
            ls=style,
            label=f"ε {f.model} = {f.epsilon:.4g}",
        )
    for v, name in ((result.lower_fence, "lower fence"), (result.upper_fence, "upper fence")):
        if v > 0:
            ax.axvline(v, color="C1", ls="--", label=f"{name} {v:.3g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(bottom=0.3 / psi.size)
    ax.set_xlabel("detection index ψ")
    ax.set_ylabel("density of ln ψ")
    verdict = "valid" if result.valid else "NOT valid"
    ax.set_title(
        f"threshold tuning ({result.model}, 1 − c = {1 - result.confidence:.2g}): "
        f"MC = {result.medcouple:.3f}, outliers {100 * result.outlier_fraction:.2f} % — {verdict}"
    )
    ax.legend(fontsize="small")
    fig.savefig(path, dpi=110)
