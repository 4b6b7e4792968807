"""The problems of a calibration, built from what the user gives: a targets file or a bag.

A bag's run conditions (terrain, speed, duration, suspension, tyre, drive, seat signal,
controller and gains, where its metrics start) come from the record xt28 writes into its custom
data (`run`, `controller_gains`); a bag without one (`ros2 bag record` on the machine) takes them
from the given options, and a given option overrides the record (said in a note). The machine's
parameters never come from the bag: the fit starts from the parameter file given (the shipped
one by default), as it would for the real machine.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

from xt28_common.errors import InputError
from xt28_opt.calibration.evaluation import RunTask
from xt28_opt.calibration.features import features
from xt28_opt.calibration.measurement import SIGNALS, measurement_of_bag
from xt28_opt.calibration.problems import BagProblem, TargetsProblem
from xt28_opt.calibration.targets import load_targets
from xt28_sim.io.bag_reader import open_bag
from xt28_sim.run.options import RunOptions, options_of_description


def targets_problem(
    path: str | Path, names: list[str] | None, machine: dict
) -> tuple[TargetsProblem, list[RunOptions]]:
    """The targets' runs (`names`, else all with fitted metrics) on the given machine
    (`machine`: params_file and overrides)."""
    targets = load_targets(path)
    runs = targets.fittable(names)
    tasks = [RunTask(dataclasses.replace(run.options, **machine), run.controller) for run in runs]
    for task in tasks:
        task.options.build()  # a run that cannot be built is refused before anything starts
    return TargetsProblem(runs, tasks), [t.options for t in tasks]


def bag_problem(
    folder: str | Path,
    given: dict,
    machine: dict,
    signals: tuple[str, ...],
    tolerance: float,
    notes: list[str],
    noise: dict[str, float] | None = None,
) -> tuple[BagProblem, list[RunOptions]]:
    """The bag's run and features (see the module docstring). `given`: RunOptions fields the
    user set, plus `controller` and `window_from_s`; `noise`: the bag's sensor noise per
    signal, which the model's features get (`features`)."""
    unknown = [s for s in signals if s not in SIGNALS]
    if unknown or not signals:
        raise InputError(f"unknown signal {unknown[:1] or ''} (signals: {', '.join(SIGNALS)})")
    if not (0.0 < tolerance <= 10.0):
        raise InputError(f"--tolerance must be in (0, 10], got {tolerance}")
    bag = open_bag(folder)
    record = _record(bag, "run")
    options = options_of_description(record)
    controller = record.get("controller", "none")
    window = float(record.get("metrics_from_s", 0.0))
    for name, value in given.items():
        if name in options and options[name] != value:
            notes.append(f"the bag records {name} = {options[name]!r}; {value!r} given instead")
    options |= {k: v for k, v in given.items() if k not in ("controller", "window_from_s")}
    controller = given.get("controller", controller)
    window = given.get("window_from_s", window)
    if not record:
        notes.append(f"{bag.path}: no xt28 run record; the run's conditions are the options'")
    seat_signal = options.get("seat_signal", RunOptions(0.0, 1.0).seat_signal)
    measured, found = measurement_of_bag(bag, seat_signal, signals)
    notes += found
    if "speed_m_s" not in options:
        raise InputError(f"{bag.path}: no run record saying the speed: give --speed")
    span = max(c.t_s[-1] for c in measured.channels.values())
    recorded = options.get("duration_s")
    if recorded is None or not bag.complete:
        options["duration_s"] = round(span + 1e-3, 3)
        if recorded is not None:
            notes.append(f"{bag.path}: the run is incomplete ({bag.status}): {span:.3f} s fitted")
    measured = measured.window(window)
    data = features(measured)
    gains = _record(bag, "controller_gains") if controller != "none" else {}
    try:
        run = RunOptions(**options, **machine)
    except TypeError as exc:
        raise InputError(f"{bag.path}: its run record cannot be used ({exc})") from None
    kept = tuple(measured.channels)
    noise_of = tuple((k, float(v)) for k, v in (noise or {}).items() if k in kept)
    task = RunTask(run, controller, gains, kept, window, data.names, noise_of)
    run.build()
    return BagProblem(data, [task], tolerance, measured), [run]


def _record(bag, key: str) -> dict:
    try:
        value = json.loads(bag.custom_data.get(key, "{}"))
    except json.JSONDecodeError:
        return {}
    return value if isinstance(value, dict) else {}
