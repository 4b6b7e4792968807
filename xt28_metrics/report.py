"""The metrics report as one JSON-ready dict: what `xt28 metrics` prints and runs record.

Keys (SI units): fs_hz, duration_s, window_from_s (the stamp the metrics start at; duration_s
runs from there), axes = {signal: {weighting, direction, k, a_w, vdv, mtvv, mtvv_exp,
crest_factor}}, a_v, vdv_max_unfactored (the largest axis VDV, no factor: the seed paper's VDV),
vdv_max_factored (the largest k·VDV), a8, vdv_exposure, eu_2002_44 = {exposure_hours, a8_action,
a8_limit, vdv_action, vdv_limit, hours_to_action = {a8, vdv}, hours_to_limit = {a8, vdv}} and,
with wheel loads, nt_n and wheels = {signal: {mean_n, dynamic_rms_n, min_n, max_n,
unloaded_fraction}}. A signal used for more than one axis is keyed "signal@direction". Values
that are not finite (hours to a threshold under zero vibration) are null.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import asdict
from typing import Any

from xt28_common.json_file import finite_or_none
from xt28_metrics.exposure import DailyExposure, daily_exposure
from xt28_metrics.terrain_friendliness import TerrainFriendliness
from xt28_metrics.whole_body import WholeBodyResult


def _axis_keys(result: WholeBodyResult) -> list[str]:
    counts = Counter(a.name for a in result.axes)
    return [a.name if counts[a.name] == 1 else f"{a.name}@{a.direction}" for a in result.axes]


def exposure_of(result: WholeBodyResult, exposure_hours: float) -> DailyExposure:
    """Directive 2002/44/EC daily exposure of a whole-body result."""
    by_dir = result.by_direction()
    return daily_exposure(
        {d: m.a_w_m_s2 for d, m in by_dir.items()},
        {d: m.vdv_m_s175 for d, m in by_dir.items()},
        result.duration_s,
        exposure_hours,
    )


def a_w_by_direction(report: dict[str, Any]) -> dict[str, float | None]:
    """The frequency-weighted r.m.s. a_w of each direction x, y, z of a report (m/s², no
    factor k; None for a direction it lacks): which axis dominates a_v."""
    by = {axis["direction"]: axis["a_w"] for axis in report.get("axes", {}).values()}
    return {d: by.get(d) for d in ("x", "y", "z")}


LIVE_METRICS = ("a_v", "vdv_max_unfactored", "a8", "nt_n")
"""What a running view shows of a report (the metrics node's /diagnostics, the Foxglove view)."""


def live_values(report: dict[str, Any] | None) -> list[tuple[str, str]]:
    """A report's live metrics as /diagnostics key/value pairs (none before the first window)."""
    if report is None:
        return []
    return [(k, f"{report[k]:.6g}") for k in LIVE_METRICS if report.get(k) is not None]


REPORT_METRICS = ("a_v", "vdv_max_unfactored", "vdv_max_factored", "a8", "vdv_exposure")
METRIC_RANGES = {  # key: (lowest, highest) value its definition allows, SI units
    **dict.fromkeys(REPORT_METRICS, (0.0, math.inf)),  # roots of means of squares and 4th powers
    "nt_n": (0.0, math.inf),  # a sum of r.m.s. dynamic wheel loads
}
"""What each scalar metric of a report can be, by its definition: a_v (m/s²), the VDVs
(m/s^1.75), A(8) (m/s²) and Nt (N) are sums and roots of squares, never negative. A target or
a limit outside its range cannot be met by any run."""


def no_metrics_report(
    fs_hz: float, duration_s: float, reason: str, window_from_s: float = 0.0
) -> dict[str, Any]:
    """The report of a signal too short for the metrics: the same keys, null, and why."""
    return (
        {"fs_hz": fs_hz, "duration_s": duration_s, "window_from_s": window_from_s, "axes": {}}
        | dict.fromkeys(REPORT_METRICS)
        | {"eu_2002_44": None, "nt_n": None, "wheels": {}, "error": reason}
    )


def metrics_report(
    result: WholeBodyResult,
    fs_hz: float,
    exposure_hours: float = 8.0,
    terrain: TerrainFriendliness | None = None,
    window_from_s: float = 0.0,
) -> dict[str, Any]:
    """Assemble the report of a whole-body result and, optionally, wheel loads."""
    exposure = exposure_of(result, exposure_hours)
    axes = {
        key: {
            "weighting": axis.weighting,
            "direction": axis.direction,
            "k": result.factor(axis),
            "a_w": m.a_w_m_s2,
            "vdv": m.vdv_m_s175,
            "mtvv": m.mtvv_m_s2,
            "mtvv_exp": m.mtvv_exp_m_s2,
            "crest_factor": finite_or_none(m.crest_factor),
        }
        for key, axis, m in zip(_axis_keys(result), result.axes, result.metrics, strict=True)
    }
    report: dict[str, Any] = {
        "fs_hz": fs_hz,
        "duration_s": result.duration_s,
        "window_from_s": window_from_s,
        "axes": axes,
        "a_v": result.a_v_m_s2,
        "vdv_max_unfactored": result.vdv_max_unfactored_m_s175,
        "vdv_max_factored": result.vdv_max_factored_m_s175,
        "a8": exposure.a8_m_s2,
        "vdv_exposure": exposure.vdv_m_s175,
        "eu_2002_44": {
            "exposure_hours": exposure.exposure_hours,
            "a8_action": exposure.a8_action,
            "a8_limit": exposure.a8_limit,
            "vdv_action": exposure.vdv_action,
            "vdv_limit": exposure.vdv_limit,
            "hours_to_action": {
                "a8": finite_or_none(exposure.hours_to_action_a8),
                "vdv": finite_or_none(exposure.hours_to_action_vdv),
            },
            "hours_to_limit": {
                "a8": finite_or_none(exposure.hours_to_limit_a8),
                "vdv": finite_or_none(exposure.hours_to_limit_vdv),
            },
        },
    }
    if terrain is not None:
        report["nt_n"] = terrain.nt_n
        report["wheels"] = {name: asdict(stats) for name, stats in terrain.wheels.items()}
    return report
