"""What a measurement is fitted on: band powers of its spectra and statistics of its loads.

Every feature is a positive number, and a calibration's residual for it is the log ratio of the
model's to the data's, divided by a relative tolerance (`residuals`): a residual of 1 is the
model off by that share, whatever the feature's size. The features (docs/calibration.md):

- `seat`: the ISO 2631-1 weighted seat acceleration (Wd on x and y, Wk on z, the seat axes'
  weightings of the metrics), its power in octave bands from 0.5 to 63 Hz, (m/s²)²;
- `chassis_rate`, `arm_angle`: the power of the chassis angular rates (roll, pitch, yaw) and of
  the six arm angles in octave bands from 0.5 to 16 Hz, (rad/s)² and rad²;
- `wheel_load`: each wheel's mean load and the standard deviation about it, N.

Spectra are Welch's (Hann window, half-overlapping segments of a quarter of the window, at most
8 s, their lengths counted in samples: times read back from a bag may differ from a run's in the
last bit, which must not change a segment); a band is kept where a segment resolves it (its
lower edge at least two frequency steps) and it lies below the channel's Nyquist frequency.
Powers below `FLOOR` of their signal's largest band power (a wheel that never moves its arm, a
locked arm) are raised to it, so that a residual compares what is there to measure.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import signal

from xt28_common.errors import InputError
from xt28_metrics.weighting import digital_weighting
from xt28_opt.calibration.measurement import SIGNALS, Channel, Measurement

SEAT_WEIGHTINGS = ("Wd", "Wd", "Wk")
"""The seat's weightings, x, y, z (ISO 2631-1 health and comfort, seated)."""
BAND_CENTRES_HZ = {
    "seat": (0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 63.0),
    "chassis_rate": (0.5, 1.0, 2.0, 4.0, 8.0, 16.0),
    "arm_angle": (0.5, 1.0, 2.0, 4.0, 8.0, 16.0),
}
"""Octave bands (edges at centre / sqrt 2 and centre x sqrt 2) per spectral signal."""
SEGMENT_MAX_S = 8.0
FLOOR = 1e-6
"""A band's power is at least this share of its signal's largest (see the module docstring)."""
MIN_WINDOW_S = 4.0


@dataclass(frozen=True)
class Features:
    """Named positive values (`names[i]`: "signal column band" or "wheel_load column stat")."""

    names: tuple[str, ...]
    values: np.ndarray


def features(
    measurement: Measurement,
    layout: tuple[str, ...] | None = None,
    noise: dict[str, float] | None = None,
) -> Features:
    """The features of a measurement; with `layout` (the names of the data's features) the same
    features in the same order, so a model's run is compared feature by feature. `noise` (per
    signal, one standard deviation per sample) adds what white sensor noise of that size adds
    on average: its spectrum, 2 sigma² / fs, to each band, and its variance to each load's
    (a model's run compared with a measurement by noisy sensors)."""
    noise = noise or {}
    names: list[str] = []
    values: list[float] = []
    for name, channel in measurement.channels.items():
        duration = channel.t_s[-1] - channel.t_s[0]
        if duration < MIN_WINDOW_S:
            raise InputError(
                f"{name}: {duration:.3g} s of samples in the window; spectra need at least "
                f"{MIN_WINDOW_S:g} s"
            )
        n, v = (_loads if name == "wheel_load" else _bands)(name, channel, noise.get(name, 0.0))
        names += n
        values += v
    found = Features(tuple(names), np.array(values))
    if layout is None:
        return found
    index = {n: i for i, n in enumerate(found.names)}
    lacking = [n for n in layout if n not in index]
    if lacking:
        raise InputError(f"the model's run lacks the features {', '.join(lacking[:3])}")
    return Features(tuple(layout), found.values[[index[n] for n in layout]])


def spectrum(name: str, channel: Channel, sigma: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies (Hz) and the one-sided PSD of each column (the seat's weighted), with the
    spectrum of white noise of `sigma` per sample added (see the module docstring)."""
    fs = channel.rate_hz
    nperseg = min(round(SEGMENT_MAX_S * fs), (len(channel.t_s) - 1) // 4)  # counts, not times
    f, psd = signal.welch(channel.values, fs=fs, nperseg=nperseg, axis=0, detrend="constant")
    psd = psd + 2.0 * sigma**2 / fs
    if name == "seat":
        gains = [np.abs(digital_weighting(w, fs).response(f)) ** 2 for w in SEAT_WEIGHTINGS]
        psd = psd * np.stack(gains, axis=1)
    return f, psd


def _bands(name: str, channel: Channel, sigma: float) -> tuple[list[str], list[float]]:
    fs = channel.rate_hz
    f, psd = spectrum(name, channel, sigma)
    df = f[1] - f[0]
    bands = [(c, c / math.sqrt(2.0), c * math.sqrt(2.0)) for c in BAND_CENTRES_HZ[name]]
    bands = [b for b in bands if b[1] >= 2.0 * df and b[2] <= fs / 2.0]
    powers = np.array([psd[(f >= lo) & (f < hi)].sum(axis=0) * df for _, lo, hi in bands])
    powers = np.maximum(powers, FLOOR * powers.max()) if powers.size else powers
    columns = SIGNALS[name].columns
    out_names = [f"{name} {col} {c:g} Hz" for c, _, _ in bands for col in columns]
    return out_names, [float(p) for p in powers.ravel()]


def _loads(name: str, channel: Channel, sigma: float) -> tuple[list[str], list[float]]:
    mean = channel.values.mean(axis=0)
    std = np.sqrt(channel.values.var(axis=0) + sigma**2)
    std = np.maximum(std, FLOOR * np.abs(mean).max())
    mean = np.maximum(mean, FLOOR * np.abs(mean).max())  # a wheel in the air
    columns = SIGNALS[name].columns
    out_names = [f"{name} {c} mean" for c in columns] + [f"{name} {c} std" for c in columns]
    return out_names, [float(x) for x in (*mean, *std)]


def residuals(model: np.ndarray, data: np.ndarray, tolerance: float) -> np.ndarray:
    """ln(model / data) / tolerance, feature by feature (see the module docstring)."""
    return np.log(model / data) / tolerance
