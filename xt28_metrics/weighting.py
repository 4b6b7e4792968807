"""ISO 2631-1 frequency weightings: analogue definitions and their digital realisation.

Digital realisation, and why it meets ±2 % (0.1-80 Hz) and ±0.5 % (0.5-20 Hz) from 500 Hz up:

1. Each analogue stage (band-limiting high-pass Hh, low-pass Hl, transition Ht, upward step Hs) is
   a second-order section mapped by the bilinear transform pre-warped at that stage's own corner
   frequency, so every corner, and every feature of the low-frequency shape, lands exactly.
2. What the bilinear transform still gets wrong is smooth and grows towards the Nyquist frequency:
   it squeezes the whole analogue axis into [0, fs/2], so every excess pole (a stage falling as
   1/f or 1/f² above its corner) reads up to 9 % low at 80 Hz when fs = 500 Hz. A five-tap
   linear-phase FIR equaliser removes it: its cosine-series magnitude is fitted by weighted linear
   least squares (one solve, no iteration, no local minima) to |H_analogue| / |H_bilinear| on a
   log grid from 0.05 Hz to 100 Hz, with a small ridge towards the identity so that at high
   sampling rates, where there is little left to correct, it stays the identity.
3. The equaliser is linear-phase, so it adds a pure delay of `delay_samples` (2) samples and no
   phase distortion. No ISO 2631 metric (r.m.s., VDV, MTVV, crest factor) depends on a pure delay.

`realisation_error` reports the achieved magnitude and phase error against the analogue H; the
test suite checks it for every weighting at 500, 1000 and 2000 Hz.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy import signal

from xt28_metrics.errors import SignalError, WeightingError

MIN_SAMPLING_RATE_HZ = 500.0
"""Lowest verified sampling rate: the weightings' band reaches 80 Hz."""

_EQUALISER_TAPS = 5
_EQUALISER_GRID_HZ = (0.05, 100.0)
_EQUALISER_RIDGE = 1e-7


@dataclass(frozen=True)
class WeightingSpec:
    """Corner frequencies (Hz) and quality factors of one ISO 2631-1 weighting (Table A.2).

    A stage whose frequencies are None is absent (its factor is 1).
    """

    name: str
    use: str
    f1_hz: float
    f2_hz: float
    f3_hz: float | None = None
    f4_hz: float | None = None
    q4: float | None = None
    f5_hz: float | None = None
    q5: float | None = None
    f6_hz: float | None = None
    q6: float | None = None

    def stages(self) -> list[tuple[np.ndarray, np.ndarray, float]]:
        """Analogue second-order stages as (numerator, denominator, pre-warp frequency in Hz).

        Polynomials are in s (rad/s), highest power first; their product is H(s) with gain 1.
        """
        w = 2.0 * math.pi
        w1, w2 = w * self.f1_hz, w * self.f2_hz
        stages = [
            (np.array([1.0, 0.0, 0.0]), np.array([1.0, math.sqrt(2.0) * w1, w1**2]), self.f1_hz),
            (np.array([w2**2]), np.array([1.0, math.sqrt(2.0) * w2, w2**2]), self.f2_hz),
        ]
        if self.f4_hz is not None:
            w4 = w * self.f4_hz
            if self.f3_hz is None:
                num = np.array([w4**2])
            else:
                w3 = w * self.f3_hz
                num = np.array([w4**2 / w3, w4**2])
            stages.append((num, np.array([1.0, w4 / self.q4, w4**2]), self.f4_hz))
        if self.f5_hz is not None:
            w5, w6 = w * self.f5_hz, w * self.f6_hz
            # (1 + p/(Q5 w5) + (p/w5)^2) / (1 + p/(Q6 w6) + (p/w6)^2) * (w5/w6)^2, rearranged.
            stages.append(
                (
                    np.array([1.0, w5 / self.q5, w5**2]),
                    np.array([1.0, w6 / self.q6, w6**2]),
                    self.f6_hz,
                )
            )
        return stages

    def analogue_response(self, f_hz: np.ndarray | float) -> np.ndarray:
        """Complex analogue H(j 2 pi f)."""
        s = 2j * math.pi * np.asarray(f_hz, dtype=float)
        h = np.ones_like(s)
        for num, den, _ in self.stages():
            h = h * np.polyval(num, s) / np.polyval(den, s)
        return h


WEIGHTINGS: dict[str, WeightingSpec] = {
    spec.name: spec
    for spec in (
        WeightingSpec("Wk", "z seat, health and comfort", 0.4, 100.0, 12.5, 12.5, 0.63,
                      2.37, 0.91, 3.35, 0.91),
        WeightingSpec("Wd", "x, y seat", 0.4, 100.0, 2.0, 2.0, 0.63),
        WeightingSpec("Wc", "x seat back", 0.4, 100.0, 8.0, 8.0, 0.63),
        WeightingSpec("We", "rotational", 0.4, 100.0, 1.0, 1.0, 0.63),
        WeightingSpec("Wj", "z head, recumbent", 0.4, 100.0, None, None, None,
                      3.75, 0.91, 5.32, 0.91),
        WeightingSpec("Wf", "motion sickness", 0.08, 0.63, None, 0.25, 0.86,
                      0.0625, 0.80, 0.10, 0.80),
    )
}  # fmt: skip


def weighting_spec(name: str) -> WeightingSpec:
    """Look a weighting up by name (Wk, Wd, Wc, We, Wj, Wf)."""
    try:
        return WEIGHTINGS[name]
    except KeyError:
        known = ", ".join(WEIGHTINGS)
        raise WeightingError(f"unknown weighting {name!r} (known: {known})") from None


@dataclass(frozen=True)
class DigitalWeighting:
    """A weighting realised at one sampling rate: second-order sections, equaliser included."""

    name: str
    fs_hz: float
    sos: np.ndarray
    delay_samples: int

    def response(self, f_hz: np.ndarray | float) -> np.ndarray:
        """Complex digital response with the equaliser's pure delay removed."""
        f = np.atleast_1d(np.asarray(f_hz, dtype=float))
        _, h = signal.sosfreqz(self.sos, worN=f, fs=self.fs_hz)
        return h * np.exp(2j * math.pi * f / self.fs_hz * self.delay_samples)


def _bilinear_prewarped(
    num: np.ndarray, den: np.ndarray, fs_hz: float, f_warp_hz: float
) -> np.ndarray:
    """One analogue stage as a digital biquad row [b0 b1 b2 1 a1 a2], exact at f_warp_hz."""
    w = 2.0 * math.pi * f_warp_hz
    k = w / math.tan(w / (2.0 * fs_hz))  # s -> k (1 - z^-1) / (1 + z^-1)
    b, a = signal.bilinear(num, den, fs=k / 2.0)
    b = np.concatenate([np.zeros(3 - len(b)), b])
    return np.concatenate([b, a]) / a[0]


def _fit_equaliser(spec: WeightingSpec, sos: np.ndarray, fs_hz: float) -> np.ndarray:
    """Five-tap symmetric FIR whose magnitude best cancels the bilinear transform's error."""
    f = np.geomspace(*_EQUALISER_GRID_HZ, 400)
    _, h_digital = signal.sosfreqz(sos, worN=f, fs=fs_hz)
    target = np.abs(spec.analogue_response(f)) / np.abs(h_digital)
    half = (_EQUALISER_TAPS - 1) // 2
    omega = 2.0 * math.pi * f / fs_hz
    basis = np.stack(
        [np.ones_like(omega)] + [2.0 * np.cos(k * omega) for k in range(1, half + 1)], 1
    )
    weights = 1.0 / (target * math.sqrt(len(f)))  # relative error, normalised
    ridge = math.sqrt(_EQUALISER_RIDGE) * np.eye(half + 1)
    identity = np.eye(half + 1)[0]
    lhs = np.vstack([basis * weights[:, None], ridge])
    rhs = np.concatenate([target * weights, math.sqrt(_EQUALISER_RIDGE) * identity])
    c, *_ = np.linalg.lstsq(lhs, rhs, rcond=None)
    return np.concatenate([c[:0:-1], c])


@lru_cache(maxsize=64)
def digital_weighting(name: str, fs_hz: float) -> DigitalWeighting:
    """The digital realisation of weighting `name` at `fs_hz` (see the module docstring)."""
    spec = weighting_spec(name)
    if not math.isfinite(fs_hz) or fs_hz < MIN_SAMPLING_RATE_HZ:
        raise WeightingError(
            f"weighting {name} needs a sampling rate of at least {MIN_SAMPLING_RATE_HZ:g} Hz "
            f"(its band reaches 80 Hz); got {fs_hz:g} Hz"
        )
    stages = np.array([_bilinear_prewarped(n, d, fs_hz, fw) for n, d, fw in spec.stages()])
    equaliser = _fit_equaliser(spec, stages, fs_hz)
    sos = np.vstack([stages, signal.tf2sos(equaliser, [1.0])])
    return DigitalWeighting(name, float(fs_hz), sos, (_EQUALISER_TAPS - 1) // 2)


def realisation_error(
    weighting: DigitalWeighting, f_hz: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Relative magnitude error and phase error (rad) of the digital against the analogue H."""
    ratio = weighting.response(f_hz) / weighting_spec(weighting.name).analogue_response(f_hz)
    return np.abs(ratio) - 1.0, np.angle(ratio)


class WeightingFilter:
    """Streaming weighting filter: chunks of any size give exactly the one-shot output.

    Samples run along the last axis: shape (n,) for one channel, (channels, n) for several.
    """

    def __init__(self, name: str, fs_hz: float, channels: int = 1) -> None:
        self.weighting = digital_weighting(name, float(fs_hz))
        self._channels = channels
        self._zi = np.zeros((self.weighting.sos.shape[0], channels, 2))

    def process(self, x: np.ndarray) -> np.ndarray:
        """Weight the next chunk of samples, continuing from the last one."""
        x = np.asarray(x, dtype=float)
        flat = x.ndim == 1
        if (1 if flat else x.shape[0]) != self._channels or x.ndim > 2:
            raise SignalError(f"filter of {self._channels} channels got samples of shape {x.shape}")
        y, self._zi = signal.sosfilt(self.weighting.sos, x[None] if flat else x, zi=self._zi)
        return y[0] if flat else y
