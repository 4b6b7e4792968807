"""A calibration's outputs: the calibrated parameter file, its tables, plots and run.

In the output folder:
- `params.yaml`: the starting parameter file with each fitted machine value marked `calibrated`,
  its source naming the data, the fit and the standard error (loadable with `--params`);
- `calibration.json`: everything below, and the parameters' starts, bounds, values, standard
  errors, correlations, identifiability, the singular values and condition number, the starts
  and the command that reruns the calibrated model;
- `residuals.csv` (per residual: data, model at the start and calibrated, both residuals),
  `jacobian.csv` (d residual / d parameter, residuals per tolerance), `correlation.csv`,
  `points.csv` (every point evaluated: values, cost; what an interrupted fit leaves);
- `fit.png`: each fitted datum against the model at the start and calibrated; `spectra.png`
  (a bag's) and `timeseries.png`: data against the calibrated model;
- `runs/<name>/`: each calibrated run's bag and metrics.json.
"""

from __future__ import annotations

import csv
import dataclasses
import time
from pathlib import Path

import numpy as np

from xt28_common import json_file
from xt28_common.errors import InputError
from xt28_common.json_file import read_json
from xt28_opt.calibration import plots
from xt28_opt.calibration.evaluation import RunTask, record
from xt28_opt.calibration.fit import Calibration
from xt28_opt.calibration.measurement import SIGNALS, Measurement, measurement_of_bag
from xt28_opt.calibration.parameters import machine_values, terrain_values
from xt28_opt.calibration.problems import CalibrationProblem
from xt28_sim.io.bag_reader import open_bag
from xt28_sim.model.params import MachineParams
from xt28_sim.run.options import RunOptions, results_json

OUTPUTS = ("params.yaml", "calibration.json", "residuals.csv", "jacobian.csv", "correlation.csv",
           "points.csv", "fit.png", "spectra.png", "timeseries.png", "runs")  # fmt: skip
"""What a calibration writes into its folder (what --overwrite removes)."""


def calibrated_params(
    calibration: Calibration, params: MachineParams, source: str
) -> MachineParams:
    """The machine with the fitted, identifiable values marked `calibrated`."""
    kept = [k for k, ok in enumerate(calibration.identifiable) if ok]
    fitted = [calibration.parameters[k] for k in kept]
    values = machine_values(fitted, [calibration.values[k] for k in kept], params)
    if not values:
        return params
    errors = "; ".join(f"{calibration.parameters[k].path} +- {calibration.std_errors[k]:.3g}"
                       for k in kept if calibration.std_errors[k] is not None
                       and not calibration.parameters[k].is_terrain)  # fmt: skip
    when = time.strftime("%Y-%m-%d", time.gmtime())
    note = f"xt28 calibrate {when}: fitted to {source}"
    return params.marked(values, "calibrated", note + (f" (std. error {errors})" if errors else ""))


def write_outputs(
    out: Path,
    calibration: Calibration,
    problem: CalibrationProblem,
    params: MachineParams,
    source: str,
    command: str,
    record_runs: bool = True,
) -> dict:
    """Every output (see the module docstring); returns calibration.json's mapping."""
    out.mkdir(parents=True, exist_ok=True)
    machine = calibrated_params(calibration, params, source)
    header = (
        f"XT28 machine parameters calibrated by xt28 calibrate to {source}.\n"
        "Fitted values are marked calibrated; the rest are the starting file's."
    )
    (out / "params.yaml").write_text(machine.to_yaml(header))
    kept = [k for k, ok in enumerate(calibration.identifiable) if ok]
    terrain = terrain_values([calibration.parameters[k] for k in kept],
                             [calibration.values[k] for k in kept])  # fmt: skip
    summary = summary_of(calibration, problem, source, command, terrain)
    (out / "calibration.json").write_text(json_file.dumps(summary, indent=2) + "\n")
    _write_csvs(out, calibration, problem)
    plots.save(plots.features_figure(residual_rows(calibration, problem), problem), out / "fit.png")
    if record_runs:
        models = {}
        for task, name in zip(problem.tasks, problem.run_names, strict=True):
            calibrated = dataclasses.replace(task.options, params_file=str(out / "params.yaml"),
                                             overrides=[], **terrain)  # fmt: skip
            folder = out / "runs" / name
            _record(folder, dataclasses.replace(task, options=calibrated))
            bag = open_bag(folder / "bag")
            models[name], _ = measurement_of_bag(bag, task.options.seat_signal, tuple(SIGNALS))
            models[name] = models[name].window(task.window_from_s)
        _plot_runs(out, problem, models)
    return summary


def _plot_runs(out: Path, problem: CalibrationProblem, models: dict[str, Measurement]) -> None:
    """spectra.png (a bag: data against the calibrated model) and timeseries.png."""
    data = problem.measured
    if data is not None:
        noise = dict(problem.tasks[0].noise)
        plots.save(plots.spectra_figure(data, models["bag"], noise), out / "spectra.png")
        series = {"data": data, "calibrated model": models["bag"]}
    else:
        series = {f"{n} (calibrated)": m for n, m in models.items()}
    plots.save(plots.timeseries_figure(series), out / "timeseries.png")


def _record(folder: Path, task: RunTask) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    result, config, described = record(task, folder / "bag")
    results = results_json(result, config, described, task.controller)
    (folder / "metrics.json").write_text(json_file.dumps(results, indent=2) + "\n")


def summary_of(
    calibration: Calibration, problem: CalibrationProblem, source: str, command: str,
    terrain: dict,
) -> dict:  # fmt: skip
    c = calibration
    return {
        "source": source,
        "command": command,
        "cost": {"start": 0.5 * float(np.sum(np.square(c.start_residuals))), "calibrated": c.cost},
        "parameters": [
            {
                "path": p.path,
                "low": p.low,
                "high": p.high,
                "start": p.start,
                "value": v,
                "std_error": e,
                "identifiable": ok,
                "why_not": w,
            }
            for p, v, e, ok, w in zip(
                c.parameters, c.values, c.std_errors, c.identifiable, c.why_not, strict=True
            )
        ],
        "correlation": c.correlation,
        "singular_values": c.singular_values,
        "condition_number": c.condition,
        "residuals": residual_rows(c, problem),
        "starts": [
            dataclasses.asdict(s)
            | {"values": [p.value(u) for p, u in zip(c.parameters, s.unit_to, strict=True)]}
            for s in c.starts
        ],
        "runs": c.runs,
        "wall_time_s": c.wall_time_s,
        "terrain_options": terrain,
        "notes": c.notes,
    }


def residual_rows(c: Calibration, problem: CalibrationProblem) -> list[dict]:
    data = problem.data_values()
    before, after = problem.model_values(c.start_results), problem.model_values(c.results)
    return [
        {"residual": n, "data": d, "model_start": b, "model": a, "start": rs, "calibrated": r}
        for n, d, b, a, rs, r in zip(c.residual_names, data, before, after, c.start_residuals,
                                     c.residuals, strict=True)
    ]  # fmt: skip


def write_points(out: Path, parameters: list, points: list[dict]) -> None:
    """points.csv: every point evaluated, in order (values, cost, why its runs failed)."""
    with (out / "points.csv").open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow([*(p.path for p in parameters), "cost", "failed"])
        for point in points:
            writer.writerow([*(repr(v) for v in point["values"]), repr(point["cost"]),
                             point["failed"]])  # fmt: skip


def _write_csvs(out: Path, c: Calibration, problem: CalibrationProblem) -> None:
    write_points(out, c.parameters, c.points)
    rows = residual_rows(c, problem)
    with (out / "residuals.csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    names = [p.path for p in c.parameters]
    with (out / "jacobian.csv").open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["residual", *names])
        for name, row in zip(c.residual_names, c.jacobian, strict=True):
            writer.writerow([name, *(f"{v:.6g}" for v in row)])
    with (out / "correlation.csv").open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["parameter", *names])
        for name, row in zip(names, c.correlation, strict=True):
            writer.writerow([name, *("" if v is None else f"{v:.4f}" for v in row)])


def calibrated_options(options: RunOptions, folder: str | Path) -> RunOptions:
    """A run on the model a calibration made (`folder`: its output): its params.yaml, and its
    fitted terrain numbers where the run's terrain reads them (the test track's obstacle scales
    on the track, nothing on an ISO 8608 profile)."""
    folder = Path(folder)
    summary_file, params_file = folder / "calibration.json", folder / "params.yaml"
    if not (summary_file.is_file() and params_file.is_file()):
        raise InputError(
            f"{folder}: not an xt28 calibrate output (no calibration.json, params.yaml)"
        )
    try:
        terrain = read_json(summary_file, "calibration.json")["terrain_options"]
    except (KeyError, TypeError) as exc:
        raise InputError(f"{summary_file}: cannot read its terrain options ({exc})") from None
    kept = {k: float(v) for k, v in terrain.items() if k in options.terrain_reads}
    return dataclasses.replace(options, params_file=str(params_file), **kept)
