"""The oscillation envelope of a measured EE velocity: how much of it oscillates [mm/s].

The EE velocity of the active DOFs (a rotational component counts as ``ω × 0.1 m``, the speed
it gives a point on the grip), high-passed above 3 Hz (zero-phase 4th-order Butterworth), its
Euclidean norm squared averaged over a centred 50 ms window, square-rooted; above 10 mm/s the
velocity oscillates. One home for the definition: the run's figures
(:mod:`drake_admittance.metrics`), the plots and ``tune``'s check that a calibration run did not
oscillate all use it. numpy and scipy only (no pydrake). Velocities in m/s, times in s.
"""

import numpy as np

#: Frequency above which velocity counts as oscillation [Hz].
OSCILLATION_BAND_HZ = 3.0
#: Radius at which a rotational velocity counts as a speed, ``ω × r`` (a hand on the grip) [m].
GRIP_RADIUS_M = 0.1
#: Length of the centred moving average of the envelope [s].
ENVELOPE_WINDOW_S = 0.05
#: Envelope above which the velocity oscillates (onset, settled) [mm/s].
OSCILLATION_ONSET_MM_S = 10.0


def highpass_velocity(v: np.ndarray, period: float, cutoff: float = OSCILLATION_BAND_HZ):
    """Zero-phase 4th-order Butterworth high-pass of ``v`` [m/s] (along axis 0) above
    ``cutoff`` Hz (``scipy.signal.sosfiltfilt``); zeros for fewer than 30 samples."""
    from scipy.signal import butter, sosfiltfilt

    v = np.asarray(v, dtype=float)
    if v.shape[0] < 30:
        return np.zeros_like(v)
    sos = butter(4, cutoff, "highpass", fs=1.0 / period, output="sos")
    return sosfiltfilt(sos, v, axis=0)


def active_velocity(v: np.ndarray, active, grip_radius: float = GRIP_RADIUS_M) -> np.ndarray:
    """The active columns of a spatial velocity ``v`` (N×6, ``[ω, v]`` [rad/s, m/s]) as speeds
    [m/s] (N×k): rotational components times ``grip_radius`` [m]."""
    v = np.asarray(v, dtype=float)
    active = np.ones(6, dtype=bool) if active is None else np.asarray(active, dtype=bool)
    scale = np.where(np.arange(6) < 3, grip_radius, 1.0)
    return v[:, active] * scale[active]


def _period(t_or_period) -> float:
    tp = np.asarray(t_or_period, dtype=float)
    if tp.ndim == 0:
        return float(tp)
    if tp.size < 2:
        raise ValueError("t: needs at least 2 samples to give a period")
    return float(np.median(np.diff(tp)))


def centred_mean(x: np.ndarray, n: int) -> np.ndarray:
    """Mean of ``x`` (1-D) over a centred window of ``n`` samples (``n`` odd; near the ends
    over the samples that exist)."""
    x = np.asarray(x, dtype=float)
    if x.size == 0:
        return x.copy()
    k = np.ones(n)
    return np.convolve(x, k, "same") / np.convolve(np.ones_like(x), k, "same")


def oscillation_envelope(
    t_or_period,
    v: np.ndarray,
    active=None,
    *,
    cutoff: float = OSCILLATION_BAND_HZ,
    window: float = ENVELOPE_WINDOW_S,
    grip_radius: float = GRIP_RADIUS_M,
) -> np.ndarray:
    """The oscillation envelope ``e`` [mm/s] (N,) of a measured EE velocity.

    Args:
        t_or_period: the tick times ``t`` [s] (N,) or the sample period [s].
        v: spatial velocity (N×6, ``[ω, v]`` [rad/s, m/s]), or already the k active speeds
            [m/s] (N×k, then ``active`` must be None and nothing is scaled).
        active: which of the 6 DOFs count (6 bools); None: all of ``v``'s columns.
        cutoff: high-pass corner [Hz]; window: centred moving-average length [s];
        grip_radius: rotational components count as ``ω × grip_radius`` [m].
    """
    h = _period(t_or_period)
    v = np.asarray(v, dtype=float)
    if v.ndim == 1:
        v = v[:, None]
    if active is not None or v.shape[1] == 6:
        v = active_velocity(v, active, grip_radius)
    hf = highpass_velocity(v, h, cutoff)
    n = max(1, int(round(window / h)))
    n += 1 - n % 2  # odd: centred
    return np.sqrt(centred_mean(np.sum(hf**2, axis=1), n)) * 1e3
