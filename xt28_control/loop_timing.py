"""The control loop's timing, measured as ros2_control's controller_manager measures a controller:
the period between the starts of successive updates, each update's execution time, and, what a
suspension needs besides, the age of the sensor sample each command answers (the node's clock
less the sample's stamp).

`LoopTiming` records them in the node as it runs (monotonic nanoseconds, a few list appends per
update) and saves them for `xt28 timing`; `timing_figures` reduces them; `VERDICT_LIMITS` are the
controller_manager's default diagnostics thresholds they are judged by.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from xt28_common.errors import InputError


@dataclass(frozen=True)
class Limits:
    """A figure's warning and error thresholds (its unit), and where they come from."""

    warn: float
    error: float
    unit: str
    source: str


CONTROLLER_MANAGER = "ros2_control controller_manager_parameters.yaml: diagnostics.threshold"
EXECUTION = f"{CONTROLLER_MANAGER}.controllers.execution_time"
PERIODICITY = f"{CONTROLLER_MANAGER}.controllers.periodicity"
VERDICT_LIMITS = {
    "execution_mean_us": Limits(1000.0, 2000.0, "µs", f"{EXECUTION}.mean_error"),
    "execution_std_us": Limits(100.0, 200.0, "µs", f"{EXECUTION}.standard_deviation"),
    "rate_mean_error_hz": Limits(5.0, 10.0, "Hz", f"{PERIODICITY}.mean_error"),
    "rate_std_hz": Limits(5.0, 10.0, "Hz", f"{PERIODICITY}.standard_deviation"),
}
"""The controller_manager's default warning and error thresholds (Jazzy): a synchronous
controller's execution time is judged against zero, its update rate against the one asked."""


FIELDS = ("starts_ns", "executions_ns", "decisions_ns", "ages_ns")


class LoopTiming:
    """The updates of a running loop: call `started()` as an update begins, `decided()` once
    its command is known and `done()` when it is out, with the stamp of the sensor sample it
    answers (None: none yet)."""

    def __init__(self) -> None:
        self.starts_ns: list[int] = []
        self.executions_ns: list[int] = []
        self.decisions_ns: list[int] = []
        """The part of each execution before the command is sent: the control law's."""
        self.ages_ns: list[int] = []
        """Sensor age at each command, node clock less stamp (-1 where no sample)."""
        self._start = self._decided = 0

    def started(self) -> None:
        self._start = time.monotonic_ns()
        self.starts_ns.append(self._start)

    def decided(self) -> None:
        self._decided = time.monotonic_ns()

    def done(self, now_ns: int, stamp_ns: int | None) -> None:
        self.executions_ns.append(time.monotonic_ns() - self._start)
        self.decisions_ns.append(self._decided - self._start)
        self.ages_ns.append(-1 if stamp_ns is None else now_ns - stamp_ns)

    def save(self, path: str | Path) -> None:
        """The samples as .npz (`FIELDS`), complete updates only."""
        n = len(self.executions_ns)
        np.savez(path, **{f: np.array(getattr(self, f)[:n], dtype=np.int64) for f in FIELDS})


def load_timing(path: str | Path) -> dict[str, np.ndarray]:
    """What `LoopTiming.save` wrote, checked."""
    try:
        with np.load(path) as data:
            samples = {k: data[k] for k in FIELDS}
    except (OSError, KeyError, ValueError) as exc:
        raise InputError(f"{path}: not a loop timing file ({exc})") from None
    if len({len(v) for v in samples.values()}) != 1:
        raise InputError(f"{path}: its timing arrays differ in length")
    return samples


def _spread(values_s: np.ndarray, prefix: str) -> dict[str, float]:
    return {
        f"{prefix}_mean_s": float(values_s.mean()),
        f"{prefix}_std_s": float(values_s.std()),
        f"{prefix}_p99_s": float(np.percentile(values_s, 99.0)),
        f"{prefix}_p999_s": float(np.percentile(values_s, 99.9)),
        f"{prefix}_max_s": float(values_s.max()),
    }


def timing_figures(samples: dict[str, np.ndarray], rate_hz: float) -> dict[str, float]:
    """Period, rate, execution time and sensor age of a loop asked to run at `rate_hz` (s, Hz):
    means, standard deviations, p99, p99.9 and maxima, the part of an execution before its
    command is sent (the decision's mean) and the overruns (updates that took longer than a
    period)."""
    if len(samples["starts_ns"]) < 3:
        raise InputError("fewer than three updates were timed: no period to measure")
    period = np.diff(samples["starts_ns"]) * 1e-9
    execution = samples["executions_ns"] * 1e-9
    ages = samples["ages_ns"][samples["ages_ns"] >= 0] * 1e-9
    rate = 1.0 / period[period > 0.0]
    figures = {
        "updates": len(execution),
        "rate_hz": float(rate_hz),
        **_spread(period, "period"),
        "period_min_s": float(period.min()),
        "rate_mean_error_hz": float(abs(rate.mean() - rate_hz)),
        "rate_std_hz": float(rate.std()),
        **_spread(execution, "execution"),
        "decision_mean_s": float(samples["decisions_ns"].mean() * 1e-9),
        "overruns": int(np.count_nonzero(execution > 1.0 / rate_hz)),
    }
    if ages.size:
        figures |= _spread(ages, "sensor_age")
    return figures


def verdicts(figures: dict[str, float]) -> dict[str, str]:
    """ok, warn or error of each figure `VERDICT_LIMITS` judges (µs figures from the s ones)."""
    values = {
        "execution_mean_us": figures["execution_mean_s"] * 1e6,
        "execution_std_us": figures["execution_std_s"] * 1e6,
        "rate_mean_error_hz": figures["rate_mean_error_hz"],
        "rate_std_hz": figures["rate_std_hz"],
    }
    return {
        name: "error" if v > VERDICT_LIMITS[name].error
        else "warn" if v > VERDICT_LIMITS[name].warn else "ok"
        for name, v in values.items()
    }  # fmt: skip
