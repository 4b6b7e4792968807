"""A calibration's outputs: the calibrated parameter file, its tables, plots and run.

In the output folder:
- `params.yaml`: the starting parameter file with each fitted machine value marked `calibrated`,
  its source naming the data, the fit and the standard error (loadable with `--params`);
- `calibration.json`: everything below, and the parameters' starts, bounds, values, standard
  errors, correlations, identifiability, the singular values and condition number, the starts
  and the command that reruns the calibrated model;
- `residuals.csv` (per residual: data, model at the start and calibrated, both residuals),
  `jacobian.csv` (d residual / d parameter, residuals per tolerance), `correlation.csv`;
- `fit.png`: data against the model at the start and calibrated;
- `runs/<name>/`: each calibrated run's bag and metrics.json.
"""

from __future__ import annotations

import csv
import dataclasses
import math
import time
from pathlib import Path

import numpy as np

from xt28_metrics import json_output
from xt28_opt.calibration.evaluation import RunTask, simulate, with_options
from xt28_opt.calibration.fit import Calibration
from xt28_opt.calibration.parameters import machine_values, terrain_values
from xt28_opt.calibration.problems import CalibrationProblem
from xt28_sim.model.params import MachineParams
from xt28_sim.run.options import results_json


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
    (out / "calibration.json").write_text(json_output.dumps(summary, indent=2) + "\n")
    _write_csvs(out, calibration, problem)
    _plot(out / "fit.png", calibration, problem)
    if record_runs:
        for task, name in zip(problem.tasks, run_names(problem), strict=True):
            calibrated = dataclasses.replace(task.options, params_file=str(out / "params.yaml"),
                                             overrides=[], **terrain)  # fmt: skip
            _record(out / "runs" / name, with_options(task, calibrated))
    return summary


def run_names(problem: CalibrationProblem) -> list[str]:
    runs = getattr(problem, "runs", None)
    return [r.name for r in runs] if runs else ["bag"]


def _record(folder: Path, task: RunTask) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    result, _ = simulate(task, bag=folder / "bag")
    config, described = task.options.build()
    results = results_json(result, config, described, task.controller)
    (folder / "metrics.json").write_text(json_output.dumps(results, indent=2) + "\n")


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
        "starts": [dataclasses.asdict(s) for s in c.starts],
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


def _write_csvs(out: Path, c: Calibration, problem: CalibrationProblem) -> None:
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


def _plot(path: Path, c: Calibration, problem: CalibrationProblem) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    rows = residual_rows(c, problem)
    groups: dict[str, list[dict]] = {}
    for row in rows:
        groups.setdefault(row["residual"].rsplit(" ", 2)[0] if problem.tasks[0].signals
                          else "targets", []).append(row)  # fmt: skip
    n = len(groups)
    cols = min(3, n)
    rows_n = math.ceil(n / cols)
    fig, axes = plt.subplots(rows_n, cols, figsize=(5 * cols, 3.2 * rows_n), squeeze=False)
    for ax, (name, items) in zip(axes.ravel(), groups.items(), strict=False):
        x = np.arange(len(items))
        for key, style, label in (("data", "ko", "data"), ("model_start", "C1x", "start"),
                                  ("model", "C0+", "calibrated")):  # fmt: skip
            values = [np.nan if r[key] is None else r[key] for r in items]
            ax.plot(x, values, style, label=label)
        ax.set_yscale("log")
        ax.set_xticks(x, [r["residual"].replace(name, "").strip() for r in items], rotation=90,
                      fontsize=6)  # fmt: skip
        ax.set_title(name, fontsize=9)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
