"""One run of a calibration: a simulation with trial parameter values, and what it is fitted on.

`evaluate(task)` is what workers run (a top-level function of picklable data, as the study's):
the run's metrics (the targets' metrics) and, for a fit to a bag, its measurement's features in
the data's layout. It never raises for a run that cannot be built or does not finish: its
result says so, and the fit treats it as a failed point.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from xt28_common.errors import InputError
from xt28_control.controller import SuspensionController
from xt28_control.gains import ControlGains
from xt28_opt.calibration.features import features
from xt28_opt.calibration.measurement import MeasurementObserver
from xt28_opt.metric_columns import TARGET_METRICS
from xt28_sim.io.run_recorder import RunBagRecorder
from xt28_sim.run.options import RunOptions, bag_set_up
from xt28_sim.run.run_status import RunStatus
from xt28_sim.run.runner import RunConfig, RunResult, Simulator


@dataclass(frozen=True)
class RunTask:
    """A run with trial values (in `options`), and what to take from it."""

    options: RunOptions
    controller: str = "none"
    gains: dict = field(default_factory=dict)
    """The controller's gains (ControlGains fields); {} for the defaults."""
    signals: tuple[str, ...] = ()
    """The measurement's signals to take (a fit to a bag); () for metrics only."""
    window_from_s: float = 0.0
    """The measurement starts here (s from its first sample)."""
    layout: tuple[str, ...] = ()
    """The data's feature names, in order."""
    noise: tuple[tuple[str, float], ...] = ()
    """The data's sensor noise per signal (`features`), added to the model's features."""


def build(task: RunTask) -> tuple[RunConfig, dict]:
    """The task's run (and its description), its controller with the task's gains."""
    controller = None
    if task.controller != "none":
        gains = ControlGains(**task.gains) if task.gains else ControlGains()
        controller = SuspensionController(task.controller, gains)
    return task.options.build(controller=controller)


def record(task: RunTask, bag: Path) -> tuple[RunResult, RunConfig, dict]:
    """The run recorded to `bag`, with its config and description."""
    config, described = build(task)
    recorder = RunBagRecorder(bag, bag_set_up(config, described, task.controller, task.gains))
    return Simulator().run(config, recorder), config, described


def evaluate(task: RunTask) -> dict:
    """{status, error, metrics {name: value or None}, features [...] or None}."""
    observer = MeasurementObserver(task.options.seat_signal, task.signals)
    try:
        config, _ = build(task)
        result = Simulator().run(config, observer)
    except InputError as exc:
        return {"status": "rejected", "error": str(exc), "metrics": {}, "features": None}
    out = {
        "status": result.status,
        "error": result.record().get("error", ""),
        "metrics": {name: metric.of(result.report) for name, metric in TARGET_METRICS.items()},
        "features": None,
    }
    if task.signals and result.status == RunStatus.FINISHED:
        try:
            measured = observer.measurement().window(task.window_from_s)
            found = features(measured, task.layout, dict(task.noise))
            out["features"] = found.values.tolist()
        except InputError as exc:
            out |= {"status": RunStatus.FAILED.value, "error": str(exc)}
    return out
