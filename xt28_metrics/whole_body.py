"""Whole-body vibration at the seat: up to three axes, their factors and the total value a_v."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from xt28_common.errors import InputError
from xt28_metrics.vibration import AxisMetrics, VibrationStream
from xt28_metrics.weighting import weighting_spec

DIRECTIONS = ("x", "y", "z")
"""Seat axes in REP 103 body axes: x forward, y left, z up."""

FACTOR_SETS: dict[str, dict[str, float]] = {
    "health": {"x": 1.4, "y": 1.4, "z": 1.0},  # ISO 2631-1 §7.2.3, seated
    "comfort": {"x": 1.0, "y": 1.0, "z": 1.0},  # ISO 2631-1 §8.2.2, seat surface
}

DEFAULT_WEIGHTINGS = {"x": "Wd", "y": "Wd", "z": "Wk"}
"""ISO 2631-1 weightings of the seat surface axes for health and comfort."""


@dataclass(frozen=True)
class AxisSpec:
    """One measured axis: its signal name, its direction (for the factors) and its weighting."""

    name: str
    direction: str
    weighting: str

    def __post_init__(self) -> None:
        if self.direction not in DIRECTIONS:
            raise InputError(f"axis direction must be one of x, y, z; got {self.direction!r}")
        weighting_spec(self.weighting)


def default_directions(n_axes: int) -> tuple[str, ...]:
    """Directions of n unnamed axes: one axis is z (vertical), two are x, y, three are x, y, z."""
    if not 1 <= n_axes <= 3:
        raise InputError(f"whole-body vibration takes 1 to 3 axes, got {n_axes}")
    return {1: ("z",), 2: ("x", "y"), 3: DIRECTIONS}[n_axes]


def seat_axes(names: Sequence[str], weightings: Sequence[str] | None = None) -> list[AxisSpec]:
    """Axis specs for signals `names` in default directions, with given or default weightings."""
    directions = default_directions(len(names))
    if weightings is None:
        weightings = [DEFAULT_WEIGHTINGS[d] for d in directions]
    if len(weightings) != len(names):
        raise InputError(f"{len(weightings)} weightings given for {len(names)} axes")
    return [AxisSpec(n, d, w) for n, d, w in zip(names, directions, weightings, strict=True)]


def factor_set(spec: str | Sequence[float] | Mapping[str, float]) -> dict[str, float]:
    """Multiplying factors by direction from 'health', 'comfort', 'KX,KY,KZ' or three numbers."""
    if isinstance(spec, Mapping):
        factors = {d: float(spec[d]) for d in DIRECTIONS}
    elif isinstance(spec, str) and spec in FACTOR_SETS:
        return dict(FACTOR_SETS[spec])
    else:
        values = spec.split(",") if isinstance(spec, str) else list(spec)
        try:
            numbers = [float(v) for v in values]
        except ValueError:
            numbers = []
        if len(numbers) != 3:
            raise InputError(f"factors must be health, comfort or KX,KY,KZ; got {spec!r}")
        factors = dict(zip(DIRECTIONS, numbers, strict=True))
    if not all(math.isfinite(k) and k > 0.0 for k in factors.values()):
        raise InputError(f"factors must be finite and positive; got {factors}")
    return factors


@dataclass(frozen=True)
class WholeBodyResult:
    """Per-axis metrics with their factors, and the combined values."""

    axes: tuple[AxisSpec, ...]
    metrics: tuple[AxisMetrics, ...]
    factors: dict[str, float]

    def factor(self, axis: AxisSpec) -> float:
        return self.factors[axis.direction]

    @property
    def duration_s(self) -> float:
        return self.metrics[0].duration_s

    @property
    def a_v_m_s2(self) -> float:
        """Vibration total value (k_x² a_wx² + k_y² a_wy² + k_z² a_wz²)^½."""
        return math.sqrt(
            sum(
                (self.factor(a) * m.a_w_m_s2) ** 2
                for a, m in zip(self.axes, self.metrics, strict=True)
            )
        )

    @property
    def vdv_max_unfactored_m_s175(self) -> float:
        """Largest VDV of an axis as measured (the seed paper's eq. 4 and its "maximum of the
        directional VDV values": no multiplying factor)."""
        return max(m.vdv_m_s175 for m in self.metrics)

    @property
    def vdv_max_factored_m_s175(self) -> float:
        """Largest k·VDV over the axes, with this evaluation's factors (the form the
        Directive's daily VDV takes, there always with 1.4, 1.4, 1)."""
        return max(
            self.factor(a) * m.vdv_m_s175 for a, m in zip(self.axes, self.metrics, strict=True)
        )

    def by_direction(self) -> dict[str, AxisMetrics]:
        return {a.direction: m for a, m in zip(self.axes, self.metrics, strict=True)}


class WholeBodyVibration:
    """Streaming ISO 2631-1 evaluation of up to three seat axes sampled together."""

    def __init__(
        self,
        axes: Sequence[AxisSpec],
        fs_hz: float,
        factors: str | Sequence[float] | Mapping[str, float] = "health",
    ) -> None:
        directions = [a.direction for a in axes]
        if not 1 <= len(axes) <= 3 or len(set(directions)) != len(directions):
            raise InputError(f"need 1 to 3 axes in distinct directions; got {directions}")
        self.axes = tuple(axes)
        self.fs_hz = float(fs_hz)
        self.factors = factor_set(factors)
        self._stream = VibrationStream([a.weighting for a in self.axes], self.fs_hz)

    def update(self, accel_m_s2: np.ndarray) -> np.ndarray:
        """Feed samples of shape (n, n_axes), columns in the order of `axes`; returns them
        weighted (m/s², unfactored)."""
        return self._stream.update(accel_m_s2)

    def result(self) -> WholeBodyResult:
        return WholeBodyResult(self.axes, self._stream.results(), self.factors)
