"""The settings a run's metrics are made with, as node parameters: the metrics node's, and the
graph recorder's for its live view, which must make them the same way."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from rclpy.node import Node

from xt28_common.errors import InputError
from xt28_common.ros.parameters import declare
from xt28_metrics.exposure import check_exposure_hours
from xt28_metrics.streaming import DEFAULT_SEAT_SIGNAL, SEAT_SIGNALS, check_seat_signal

SETTINGS = (
    ("exposure_hours", 8.0, "daily exposure, h"),
    ("seat_signal", DEFAULT_SEAT_SIGNAL,
     f"what the metrics weight, one of {', '.join(SEAT_SIGNALS)}"),
    ("window_from_s", 0.0, "the stamp the metrics start at, s (the run's)"),
)  # fmt: skip


def declare_metrics_settings(node: Node) -> None:
    for name, default, description in SETTINGS:
        declare(node, name, default, description)


def check_metrics_settings(values: Mapping[str, Any]) -> None:
    """Refuses (InputError) a setting among `values` (parameter name -> value) out of range."""
    if "exposure_hours" in values:
        check_exposure_hours(values["exposure_hours"])
    if "seat_signal" in values:
        check_seat_signal(values["seat_signal"])
    if not values.get("window_from_s", 0.0) >= 0.0:
        raise InputError("window_from_s must be a time >= 0 s")


def metrics_settings(node: Node) -> tuple[str, float, float]:
    """(seat signal, window start in s, exposure in h), as the node's parameters say."""
    value = node.get_parameter
    return (value("seat_signal").value, value("window_from_s").value,
            value("exposure_hours").value)  # fmt: skip
