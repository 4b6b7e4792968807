"""Targets: named runs with the metrics measured or published for them.

A targets file (YAML) has a `source` (where the figures come from), optionally the
`study_terrain` they belong to, and `runs`: per name either `run` (the run's options, as a study
terrain gives them: terrain, speed, duration, suspension, tyre, ...) and optionally `controller`
(a strategy with default gains, or none), or `design` (a machine the file does not define, such
as an optimised design: compared, never fitted); and `metrics`: per metric its `value` and,
where it is fitted, its `tolerance` (same unit). The shipped file is the seed paper's Table 1,
`targets/baez_table1.yaml`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from xt28_common.errors import InputError
from xt28_common.yaml_file import mapping_of, read_mapping, typed
from xt28_control.laws import STRATEGIES
from xt28_opt.metric_columns import TARGET_METRICS
from xt28_sim.run.options import RunOptions

CONTROLLERS = ("none", *STRATEGIES)


@dataclass(frozen=True)
class Target:
    metric: str
    value: float
    tolerance: float | None
    """None: compared, not fitted."""


@dataclass(frozen=True)
class TargetRun:
    name: str
    targets: tuple[Target, ...]
    options: RunOptions | None = None
    """The run; None for a design the file does not define."""
    controller: str = "none"
    design: str = ""

    @property
    def fitted(self) -> tuple[Target, ...]:
        return tuple(t for t in self.targets if t.tolerance is not None)


@dataclass(frozen=True)
class Targets:
    source: str
    runs: dict[str, TargetRun]
    study_terrain: str = ""

    def fittable(self, names: list[str] | None = None) -> list[TargetRun]:
        """The runs a fit uses: `names`, else every run the file defines with fitted metrics;
        a named run that cannot be fitted is an error saying why."""
        chosen = names or [n for n, r in self.runs.items() if r.options is not None and r.fitted]
        out = []
        for name in chosen:
            run = self.runs.get(name)
            if run is None:
                raise InputError(f"no target run {name!r} (runs: {', '.join(self.runs)})")
            if run.options is None:
                raise InputError(f"target run {name!r} is {run.design}, not a run to simulate")
            if not run.fitted:
                raise InputError(f"target run {name!r} has no metric with a tolerance to fit")
            out.append(run)
        if not out:
            raise InputError("the targets have no run with a metric to fit")
        return out


def shipped_targets(name: str = "baez_table1") -> Path:
    return Path(str(resources.files("xt28_opt") / "targets" / f"{name}.yaml"))


def load_targets(path: str | Path) -> Targets:
    path = Path(path)
    where = str(path)
    data = mapping_of(where, "the file", read_mapping(path, "targets file", "a mapping"),
                      {"source", "study_terrain", "runs"})  # fmt: skip
    if not data.get("source"):
        raise InputError(f"{where}: say where the figures come from (source)")
    runs_data = data.get("runs")
    if not isinstance(runs_data, dict) or not runs_data:
        raise InputError(f"{where}: runs must map names to runs")
    runs = {str(name): _run(where, str(name), value) for name, value in runs_data.items()}
    return Targets(typed(where, "source", data["source"], "str"), runs,
                   typed(where, "study_terrain", data.get("study_terrain", ""), "str"))  # fmt: skip


def _run(where: str, name: str, value) -> TargetRun:
    what = f"run {name}"
    value = mapping_of(where, what, value, {"run", "controller", "design", "metrics"})
    if ("run" in value) == ("design" in value):
        raise InputError(f"{where}: {what} needs either run (its options) or design")
    options = RunOptions.from_mapping(value["run"], where, what) if "run" in value else None
    controller = typed(where, f"{what}: controller", value.get("controller", "none"), "str")
    if controller not in CONTROLLERS:
        raise InputError(f"{where}: {what}: controller must be one of {', '.join(CONTROLLERS)}")
    metrics = mapping_of(where, f"{what}: metrics", value.get("metrics") or {}, set(TARGET_METRICS))
    if not metrics:
        raise InputError(f"{where}: {what}: no metrics (known: {', '.join(TARGET_METRICS)})")
    targets = []
    for metric, entry in metrics.items():
        entry = mapping_of(where, f"{what}: {metric}", entry, {"value", "tolerance"})
        target = typed(where, f"{what}: {metric}: value", entry.get("value"), "float")
        unit = TARGET_METRICS[metric].unit
        low, high = TARGET_METRICS[metric].bounds()
        if not low <= target <= high:
            span = f"at least {low:g}" if math.isinf(high) else f"in [{low:g}, {high:g}]"
            raise InputError(f"{where}: {what}: {metric}: value {target:g} {unit} is impossible: "
                             f"{metric} is {span} {unit} by its definition")  # fmt: skip
        tolerance = entry.get("tolerance")
        if tolerance is not None:
            tolerance = typed(where, f"{what}: {metric}: tolerance", tolerance, "float")
            if not (math.isfinite(tolerance) and tolerance > 0.0):
                raise InputError(f"{where}: {what}: {metric}: the tolerance must be positive")
        targets.append(Target(metric, target, tolerance))
    design = typed(where, f"{what}: design", value.get("design", ""), "str")
    return TargetRun(name, tuple(targets), options, controller, design)
