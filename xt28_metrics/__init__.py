"""xt28_metrics: ISO 2631-1 ride metrics, Directive 2002/44/EC exposure, terrain friendliness.

Pure Python (numpy, scipy), no ROS. Every metric is a streaming accumulator fed in chunks of any
size; a batch evaluation is one chunk.
"""

from xt28_metrics.errors import CsvError, InputError, SignalError, WeightingError
from xt28_metrics.exposure import DailyExposure, daily_exposure
from xt28_metrics.report import metrics_report
from xt28_metrics.terrain_friendliness import TerrainFriendliness, WheelLoads, WheelLoadStats
from xt28_metrics.vibration import AxisMetrics, AxisVibration
from xt28_metrics.weighting import (
    WEIGHTINGS,
    WeightingFilter,
    digital_weighting,
    realisation_error,
)
from xt28_metrics.whole_body import (
    AxisSpec,
    WholeBodyResult,
    WholeBodyVibration,
    factor_set,
    seat_axes,
)

__all__ = [
    "WEIGHTINGS",
    "AxisMetrics",
    "AxisSpec",
    "AxisVibration",
    "CsvError",
    "DailyExposure",
    "InputError",
    "SignalError",
    "TerrainFriendliness",
    "WeightingError",
    "WeightingFilter",
    "WheelLoadStats",
    "WheelLoads",
    "WholeBodyResult",
    "WholeBodyVibration",
    "daily_exposure",
    "digital_weighting",
    "factor_set",
    "metrics_report",
    "realisation_error",
    "seat_axes",
]
