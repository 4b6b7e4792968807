"""Terrain friendliness from tyre normal forces: Nt of the seed paper's eq. 1 and per-wheel stats.

Nt = sum_j [1/T ∫ N_j(t)² dt]^½, N_j the dynamic normal force of wheel j: its normal force minus
its static value. The static value is given (the simulator knows its equilibrium) or, for a
measured record, taken as the wheel's mean over the record.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from xt28_common.errors import InputError
from xt28_metrics.errors import SignalError


@dataclass(frozen=True)
class WheelLoadStats:
    """Statistics of one wheel's normal force, in newtons."""

    mean_n: float
    dynamic_rms_n: float
    min_n: float
    max_n: float
    unloaded_fraction: float
    """Fraction of samples at or below the unloaded threshold (a lifted wheel)."""


@dataclass(frozen=True)
class TerrainFriendliness:
    wheels: dict[str, WheelLoadStats]

    @property
    def nt_n(self) -> float:
        """Sum over the wheels of the r.m.s. dynamic normal force (seed eq. 1)."""
        return sum(w.dynamic_rms_n for w in self.wheels.values())


class WheelLoads:
    """Streaming wheel-load statistics; sums are kept about a per-wheel shift for precision."""

    def __init__(
        self,
        names: Sequence[str],
        static_n: Sequence[float] | None = None,
        unloaded_below_n: float = 0.0,
    ) -> None:
        if not names:
            raise InputError("need at least one wheel-load signal")
        if static_n is not None and len(static_n) != len(names):
            raise InputError(f"{len(static_n)} static loads given for {len(names)} wheels")
        self.names = tuple(names)
        self._static = None if static_n is None else np.asarray(static_n, dtype=float)
        self._threshold = float(unloaded_below_n)
        self._shift: np.ndarray | None = self._static
        k = len(names)
        self._n = 0
        self._sum = np.zeros(k)
        self._sum_sq = np.zeros(k)
        self._min = np.full(k, np.inf)
        self._max = np.full(k, -np.inf)
        self._unloaded = np.zeros(k, dtype=np.int64)

    def update(self, loads_n: np.ndarray) -> None:
        """Feed normal forces of shape (n, n_wheels), columns in the order of `names`."""
        x = np.asarray(loads_n, dtype=float)
        if x.ndim != 2 or x.shape[1] != len(self.names):
            raise SignalError(
                f"expected wheel loads of shape (n, {len(self.names)}), got {x.shape}"
            )
        if x.shape[0] == 0:
            return
        if not np.all(np.isfinite(x)):
            raise SignalError("wheel loads contain NaN or infinite values")
        if self._shift is None:
            self._shift = x[0].copy()
        d = x - self._shift
        self._sum += d.sum(axis=0)
        self._sum_sq += (d * d).sum(axis=0)
        self._min = np.minimum(self._min, x.min(axis=0))
        self._max = np.maximum(self._max, x.max(axis=0))
        self._unloaded += np.count_nonzero(x <= self._threshold, axis=0)
        self._n += x.shape[0]

    def result(self, static_n: Sequence[float] | None = None) -> TerrainFriendliness:
        """The statistics so far; the dynamic force is taken about `static_n` if given, else
        about the static loads given at construction, else about each wheel's mean."""
        if self._n == 0:
            raise SignalError("no wheel-load samples")
        mean_d = self._sum / self._n
        static = self._static if static_n is None else np.asarray(static_n, dtype=float)
        if static is None:
            dyn_ms = self._sum_sq / self._n - mean_d**2  # about the mean
        else:
            if static.shape != (len(self.names),):
                raise InputError(f"{static.size} static loads given for {len(self.names)} wheels")
            offset = static - self._shift  # zero when the sums were kept about the static loads
            dyn_ms = self._sum_sq / self._n - 2.0 * offset * mean_d + offset**2
        wheels = {
            name: WheelLoadStats(
                mean_n=float(self._shift[j] + mean_d[j]),
                dynamic_rms_n=math.sqrt(max(float(dyn_ms[j]), 0.0)),
                min_n=float(self._min[j]),
                max_n=float(self._max[j]),
                unloaded_fraction=float(self._unloaded[j]) / self._n,
            )
            for j, name in enumerate(self.names)
        }
        return TerrainFriendliness(wheels)
