"""ISO 2631-1 §6 metrics of weighted acceleration axes, accumulated as the signal streams in.

The streaming accumulator is the only implementation: a batch evaluation is one chunk. Chunks of
any size give the one-chunk results to rounding (the test suite checks 1e-9 relative). Axes
sampled together are processed together, one set of array operations per chunk.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import signal

from xt28_metrics.errors import SignalError
from xt28_metrics.weighting import WeightingFilter

RUNNING_RMS_TAU_S = 1.0
MIN_DURATION_S = RUNNING_RMS_TAU_S
"""The shortest signal the metrics take: one running r.m.s. window (MTVV needs a full one)."""
"""Integration time of the running r.m.s. for MTVV (ISO 2631-1 §6.3.1 recommends 1 s)."""


@dataclass(frozen=True)
class AxisMetrics:
    """Metrics of one frequency-weighted acceleration axis (SI units)."""

    weighting: str
    duration_s: float
    a_w_m_s2: float
    """Weighted r.m.s. acceleration over the whole signal."""
    vdv_m_s175: float
    """Fourth-power vibration dose value, m/s^1.75."""
    mtvv_m_s2: float
    """Maximum transient vibration value: peak of the linear 1 s running r.m.s."""
    mtvv_exp_m_s2: float
    """Peak of the exponential running r.m.s. with time constant 1 s."""
    peak_m_s2: float
    """Largest |a_w(t)|."""

    @property
    def crest_factor(self) -> float:
        """Peak over r.m.s. of the weighted signal (nan for a zero signal)."""
        return self.peak_m_s2 / self.a_w_m_s2 if self.a_w_m_s2 > 0.0 else math.nan


class VibrationStream:
    """Streaming a_w, VDV, MTVV (linear and exponential, tau = 1 s) and peak of k axes.

    Running r.m.s. values count from the first instant a full window exists (t0 >= tau), for both
    forms. The exponential form is the mean square filtered by m[n] = a m[n-1] + (1 - a) a_w[n]^2,
    a = exp(-dt / tau), so that a constant input gives exactly its own level.
    """

    def __init__(
        self, weightings: Sequence[str], fs_hz: float, tau_s: float = RUNNING_RMS_TAU_S
    ) -> None:
        self.weightings = tuple(weightings)
        self.fs_hz = float(fs_hz)
        k = len(self.weightings)
        self._filters = [
            (WeightingFilter(w, self.fs_hz, channels=len(cols)), cols)
            for w, cols in _columns_by_weighting(self.weightings).items()
        ]
        self._window = round(tau_s * self.fs_hz)
        self._alpha = math.exp(-1.0 / (tau_s * self.fs_hz))
        # State is channel-major (k, n): reductions run along contiguous rows.
        self._tail_sq = np.zeros((k, self._window))  # squares of the last `window` samples
        self._exp_zi = np.zeros((k, 1))
        self._n = 0
        self._sum_sq = np.zeros(k)
        self._sum_4th = np.zeros(k)
        self._peak = np.zeros(k)
        self._max_window_ms = np.zeros(k)
        self._max_exp_ms = np.zeros(k)

    @property
    def n_samples(self) -> int:
        return self._n

    def update(self, accel_m_s2: np.ndarray) -> np.ndarray:
        """Feed unweighted samples of shape (n, k); returns the weighted samples."""
        x = np.asarray(accel_m_s2, dtype=float)
        if x.ndim != 2 or x.shape[1] != len(self.weightings):
            raise SignalError(
                f"expected acceleration samples of shape (n, {len(self.weightings)}), got {x.shape}"
            )
        if x.shape[0] == 0:
            return x
        if not np.isfinite(x).all():
            raise SignalError("acceleration samples contain NaN or infinite values")
        # Finite samples can still overflow the squares (1e300 m/s²): the metrics are then
        # infinite, which the report writes as null, so numpy's warnings would only be noise.
        with np.errstate(over="ignore", invalid="ignore"):
            aw = self._weight(np.ascontiguousarray(x.T))
            sq = aw * aw
            self._sum_sq += sq.sum(axis=1)
            self._sum_4th += (sq * sq).sum(axis=1)
            np.maximum(self._peak, np.abs(aw).max(axis=1), out=self._peak)
            self._update_running(sq)
        self._n += x.shape[0]
        return aw.T

    def _weight(self, x: np.ndarray) -> np.ndarray:
        if len(self._filters) == 1:
            return self._filters[0][0].process(x)
        aw = np.empty_like(x)
        for filt, rows in self._filters:
            aw[rows] = filt.process(x[rows])
        return aw

    def _update_running(self, sq: np.ndarray) -> None:
        n_window, n_new = self._window, sq.shape[1]
        first_full = max(0, n_window - 1 - self._n)  # first new sample with t0 >= tau
        # Linear window: sums over the last `n_window` squares ending at each new sample.
        ext = np.concatenate([self._tail_sq, sq], axis=1)
        cum = np.cumsum(ext, axis=1)
        window_sums = cum[:, n_window:] - cum[:, :n_new]
        self._tail_sq = ext[:, -n_window:]
        # Exponential window.
        ms, self._exp_zi = signal.lfilter(
            [1.0 - self._alpha], [1.0, -self._alpha], sq, axis=1, zi=self._exp_zi
        )
        if first_full < n_new:
            window_max = window_sums[:, first_full:].max(axis=1)
            np.maximum(self._max_window_ms, window_max, out=self._max_window_ms)
            np.maximum(self._max_exp_ms, ms[:, first_full:].max(axis=1), out=self._max_exp_ms)

    def results(self) -> tuple[AxisMetrics, ...]:
        """Metrics of everything fed so far, one per axis."""
        if self._n < self._window:
            raise SignalError(
                f"signal of {self._n / self.fs_hz:g} s is shorter than the "
                f"{self._window / self.fs_hz:g} s running r.m.s. window"
            )
        a_w = np.sqrt(self._sum_sq / self._n)
        vdv = (self._sum_4th / self.fs_hz) ** 0.25
        mtvv = np.sqrt(np.maximum(self._max_window_ms, 0.0) / self._window)
        mtvv_exp = np.sqrt(self._max_exp_ms)
        return tuple(
            AxisMetrics(
                weighting=w,
                duration_s=self._n / self.fs_hz,
                a_w_m_s2=float(a_w[j]),
                vdv_m_s175=float(vdv[j]),
                mtvv_m_s2=float(mtvv[j]),
                mtvv_exp_m_s2=float(mtvv_exp[j]),
                peak_m_s2=float(self._peak[j]),
            )
            for j, w in enumerate(self.weightings)
        )


class AxisVibration:
    """One axis: a `VibrationStream` fed 1-D chunks."""

    def __init__(self, weighting: str, fs_hz: float, tau_s: float = RUNNING_RMS_TAU_S) -> None:
        self._stream = VibrationStream([weighting], fs_hz, tau_s)

    def update(self, accel_m_s2: np.ndarray) -> np.ndarray:
        """Feed unweighted samples of shape (n,); returns the weighted samples."""
        x = np.asarray(accel_m_s2, dtype=float)
        if x.ndim != 1:
            raise SignalError(f"an axis takes a 1-D chunk of samples, got shape {x.shape}")
        return self._stream.update(x[:, None])[:, 0]

    def result(self) -> AxisMetrics:
        return self._stream.results()[0]


def _columns_by_weighting(weightings: Sequence[str]) -> dict[str, list[int]]:
    groups: dict[str, list[int]] = {}
    for column, w in enumerate(weightings):
        groups.setdefault(w, []).append(column)
    return groups
