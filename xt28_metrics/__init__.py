"""xt28_metrics: ISO 2631-1 ride metrics, Directive 2002/44/EC exposure, terrain friendliness.

Pure Python (numpy, scipy), no ROS. Every metric is a streaming accumulator fed in chunks of any
size; a batch evaluation is one chunk. The names below load on first use (PEP 562), so that a
command importing only `xt28_metrics.errors` does not pay for scipy.
"""

from __future__ import annotations

import importlib
from typing import Any

_WHERE = {
    "SignalError": "errors",
    "WeightingError": "errors",
    "DailyExposure": "exposure",
    "daily_exposure": "exposure",
    "metrics_report": "report",
    "TerrainFriendliness": "terrain_friendliness",
    "WheelLoads": "terrain_friendliness",
    "WheelLoadStats": "terrain_friendliness",
    "AxisMetrics": "vibration",
    "AxisVibration": "vibration",
    "WEIGHTINGS": "weighting",
    "WeightingFilter": "weighting",
    "digital_weighting": "weighting",
    "realisation_error": "weighting",
    "AxisSpec": "whole_body",
    "WholeBodyResult": "whole_body",
    "WholeBodyVibration": "whole_body",
    "factor_set": "whole_body",
    "seat_axes": "whole_body",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str) -> Any:
    if name not in _WHERE:
        raise AttributeError(f"module 'xt28_metrics' has no attribute {name!r}")
    return getattr(importlib.import_module(f"xt28_metrics.{_WHERE[name]}"), name)


def __dir__() -> list[str]:
    return __all__
