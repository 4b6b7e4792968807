"""What a calibration fits: the runs it makes and the residuals of their results.

A `CalibrationProblem` gives the runs of one trial (its `tasks`, to which a fit gives the trial
values) and turns their results into residuals, each scaled by its tolerance; a new kind of data
is a new problem class. Two ship: `TargetsProblem` (metrics of named runs against their target
values) and `BagProblem` (a run's features against a bag's).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from xt28_opt.calibration.evaluation import RunTask
from xt28_opt.calibration.features import Features, residuals
from xt28_opt.calibration.measurement import SIGNALS, Measurement
from xt28_opt.calibration.targets import TargetRun
from xt28_opt.metric_columns import TARGET_METRICS
from xt28_sim.run.run_status import RunStatus

FAILED_RESIDUAL = 1e3
"""Every residual of a trial whose run did not finish (it tipped over, went unstable, or its
values could not be built): far worse than any run that did, so the fit steps back."""


class CalibrationProblem:
    tasks: list[RunTask]
    """The runs of one trial, before its values are applied."""
    residual_names: tuple[str, ...]
    measured: Measurement | None = None
    """The data's measurement, where the data are one (for plots)."""

    def residuals(self, results: list[dict]) -> np.ndarray:
        """The residuals of one trial's results (one per task, `evaluation.evaluate`'s)."""
        raise NotImplementedError

    def model_values(self, results: list[dict]) -> list[float | None]:
        """What the model gave for each residual's datum, in residual order."""
        raise NotImplementedError

    def data_values(self) -> list[float]:
        raise NotImplementedError

    @property
    def run_names(self) -> list[str]:
        """A name for each task's run (its folder under runs/)."""
        raise NotImplementedError

    def group_of(self, residual: str) -> str:
        """The plot panel a residual goes in."""
        raise NotImplementedError

    def axis_label(self, group: str) -> str:
        """What a plot panel's values are, with their unit."""
        raise NotImplementedError

    def tick_label(self, residual: str) -> str:
        """A residual's name within its panel."""
        return residual.removeprefix(self.group_of(residual)).strip()

    def failed(self, results: list[dict]) -> str:
        """Why a trial's runs gave no residuals ('' if they did)."""
        bad = [
            r
            for i, r in enumerate(results)
            if r["status"] != RunStatus.FINISHED or self._lacks(i, r)
        ]
        return "; ".join(f"{r['status']}: {r['error'] or 'no metrics'}" for r in bad)

    def _lacks(self, index: int, result: dict) -> bool:
        """The finished run `index` still lacks what its residuals need."""
        return False


@dataclass
class TargetsProblem(CalibrationProblem):
    """Named runs' metrics against their targets: (model - target) / tolerance."""

    runs: list[TargetRun]
    tasks: list[RunTask]

    @property
    def residual_names(self) -> tuple[str, ...]:
        return tuple(f"{run.name} {t.metric}" for run in self.runs for t in run.fitted)

    def residuals(self, results: list[dict]) -> np.ndarray:
        if self.failed(results):
            return np.full(len(self.residual_names), FAILED_RESIDUAL)
        out = []
        for run, result in zip(self.runs, results, strict=True):
            out += [(result["metrics"][t.metric] - t.value) / t.tolerance for t in run.fitted]
        return np.array(out)

    def _lacks(self, index: int, result: dict) -> bool:
        return any(result["metrics"].get(t.metric) is None for t in self.runs[index].fitted)

    def model_values(self, results: list[dict]) -> list[float | None]:
        """The fitted metrics' values of a trial, in residual order."""
        return [r["metrics"].get(t.metric) for run, r in zip(self.runs, results, strict=True)
                for t in run.fitted]  # fmt: skip

    def data_values(self) -> list[float]:
        return [t.value for run in self.runs for t in run.fitted]

    @property
    def run_names(self) -> list[str]:
        return [run.name for run in self.runs]

    def group_of(self, residual: str) -> str:
        return residual.split(" ")[0]

    def axis_label(self, group: str) -> str:
        return "metric, in its unit (on each tick)"

    def tick_label(self, residual: str) -> str:
        metric = residual.split(" ")[-1]
        return f"{metric}, {TARGET_METRICS[metric].unit}"


@dataclass
class BagProblem(CalibrationProblem):
    """A run's features against a bag's: ln(model / data) / tolerance (`features`)."""

    data: Features
    tasks: list[RunTask]
    tolerance: float
    measured: Measurement | None = None
    """The data's measurement (for plots)."""

    @property
    def residual_names(self) -> tuple[str, ...]:
        return self.data.names

    def residuals(self, results: list[dict]) -> np.ndarray:
        if self.failed(results):
            return np.full(len(self.residual_names), FAILED_RESIDUAL)
        return residuals(np.array(results[0]["features"]), self.data.values, self.tolerance)

    def _lacks(self, index: int, result: dict) -> bool:
        return result["features"] is None

    def model_values(self, results: list[dict]) -> list[float | None]:
        return list(results[0]["features"] or [None] * len(self.data.names))

    def data_values(self) -> list[float]:
        return self.data.values.tolist()

    @property
    def run_names(self) -> list[str]:
        return ["bag"]

    def group_of(self, residual: str) -> str:
        """'seat x 2 Hz' -> 'seat x'; 'wheel_load wheel_fl mean' -> 'wheel_load'."""
        return residual.rsplit(" ", 2)[0]

    def axis_label(self, group: str) -> str:
        signal = SIGNALS[group.split(" ")[0]]
        if group == "wheel_load":
            return f"{signal.quantity}: mean, std. deviation, {signal.unit}"
        return f"{signal.quantity}:\noctave-band power, ({signal.unit})²"
