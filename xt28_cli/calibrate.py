"""`xt28 calibrate`: fit machine, tyre, drive and terrain parameters to measurements.

From targets (`--targets FILE.yaml`: named runs with measured or published metrics, such as the
seed paper's Table 1, `--targets baez_table1`) or from a bag (`--bag BAG`: a recorded run, the
simulator's or the real machine's; its spectra and wheel loads). Writes into DIR the calibrated
parameter file (params.yaml, for `--params`), calibration.json, residuals.csv, jacobian.csv,
correlation.csv, points.csv, plots and runs/ (the calibrated runs' bags). See
docs/calibration.md.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from xt28_cli.run_options import add_run_options, given_options, run_option_fields
from xt28_common.errors import InputError
from xt28_control.laws import STRATEGIES
from xt28_opt.calibration.fit import FitSettings, calibrate
from xt28_opt.calibration.measurement import MACHINE_NOISE, SIGNALS
from xt28_opt.calibration.parameters import fit_parameters, parse_fit
from xt28_opt.calibration.report import OUTPUTS, write_outputs, write_points
from xt28_opt.calibration.sources import bag_problem, targets_problem
from xt28_opt.calibration.targets import shipped_targets
from xt28_opt.evaluators import make_evaluator
from xt28_sim.io.output_folder import output_folder
from xt28_sim.model.params import load_params
from xt28_sim.run.options import option_spec


def add_arguments(parser: argparse.ArgumentParser) -> None:
    data = parser.add_mutually_exclusive_group(required=True)
    data.add_argument("--targets", metavar="FILE.yaml",
                      help="named runs with target metrics; 'baez_table1' is the seed paper's "
                      "Table 1 (shipped)")  # fmt: skip
    data.add_argument("--bag", type=Path, metavar="BAG", help="a recorded run (any rosbag2 bag)")
    parser.add_argument("--fit", action="append", required=True, metavar="PATH=LOW:HIGH",
                        help="a parameter to fit and its bounds: a machine parameter "
                        "(tire.vertical_stiffness_n_per_m=4e5:1e6, sensors.seat_position_m[2]="
                        "2:3.5) or a terrain's number (terrain.obstacle_height_scale=0.5:2); "
                        "repeat for each")  # fmt: skip
    parser.add_argument(
        "--runs",
        action="append",
        metavar="NAME",
        help="targets: the runs to fit (default: every run with fitted metrics)",
    )
    parser.add_argument("--signals",
                        help=f"bag: the signals to fit, of {', '.join(SIGNALS)} (default: all "
                        "the bag holds)")  # fmt: skip
    parser.add_argument(
        "--sensor-noise",
        metavar="SIGNAL=SIGMA,...|machine|none",
        help="bag: the sensors' white noise per sample (seat m/s², chassis_rate rad/s, "
        "arm_angle rad, wheel_load N), added to the model's spectra as the data have it; "
        "machine: the XT28's (docs/interfaces.md); default none (a simulated bag)",
    )
    parser.add_argument(
        "--tolerance",
        type=float,
        default=0.05,
        help="bag: the relative tolerance of each feature (default 0.05)",
    )
    parser.add_argument(
        "--params",
        type=Path,
        metavar="FILE.yaml",
        help="the machine to start from (default: the shipped file)",
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a starting parameter",
    )
    conditions = parser.add_argument_group(
        "a bag's run conditions", "where the bag has no xt28 run record (a given one overrides it)"
    )
    add_run_options(conditions, CONDITIONS, require=False)
    conditions.add_argument("--controller", choices=("none", *STRATEGIES))
    conditions.add_argument(
        "--window-from",
        type=float,
        metavar="S",
        help="fit from this time on (s after the first sample)",
    )
    parser.add_argument("--starts", type=int, default=1, metavar="N",
                        help="starts of the fit: the starting values, then a Latin hypercube "
                        "over the bounds (default 1)")  # fmt: skip
    parser.add_argument("--seed", type=int, default=0, help="seed of the further starts")
    parser.add_argument(
        "--max-trials",
        type=int,
        default=30,
        metavar="N",
        help="residual evaluations per start, Jacobians aside (default 30)",
    )
    parser.add_argument("--workers", type=int, default=2, metavar="N", help="local processes")
    parser.add_argument("--dask", metavar="tcp://HOST:PORT", help="a Dask scheduler instead")
    parser.add_argument(
        "--no-runs", action="store_true", help="do not record the calibrated runs (runs/)"
    )
    parser.add_argument("--out", type=Path, required=True, metavar="DIR")
    parser.add_argument(
        "--overwrite",
        action="store_true",
        help="--out may hold an earlier calibration: its outputs are removed",
    )


CONDITIONS = tuple(f.name for f in run_option_fields() if option_spec(f).condition)
"""The run options a bag's conditions may be given by (where it has no xt28 run record)."""


def given_conditions(args: argparse.Namespace) -> dict:
    """The run conditions given for a bag, as RunOptions fields (and controller, window)."""
    chosen = {"controller": args.controller, "window_from_s": args.window_from}
    return given_options(args, CONDITIONS) | {k: v for k, v in chosen.items() if v is not None}


def sensor_noise(text: str) -> dict[str, float]:
    """--sensor-noise: 'none', 'machine' (MACHINE_NOISE) or SIGNAL=SIGMA pairs."""
    if text in ("none", "machine"):
        return dict(MACHINE_NOISE) if text == "machine" else {}
    out = {}
    for pair in text.split(","):
        name, sep, value = pair.partition("=")
        try:
            sigma = float(value)
        except ValueError:
            sigma = -1.0
        if not sep or name.strip() not in SIGNALS or not (0.0 <= sigma < 1e6):
            raise InputError(
                f"--sensor-noise {text!r}: give SIGNAL=SIGMA pairs (signals: "
                f"{', '.join(SIGNALS)}; sigma >= 0), machine or none"
            )
        out[name.strip()] = sigma
    return out


def run(args: argparse.Namespace) -> int:
    notes: list[str] = []
    specs = [parse_fit(text) for text in args.fit]
    settings = FitSettings(args.starts, args.seed, args.max_trials).validated()
    params = load_params(args.params, args.set)
    machine = {"params_file": str(args.params) if args.params else "", "overrides": args.set}
    if args.targets:
        given = given_conditions(args)
        if given or args.signals is not None or args.sensor_noise is not None:
            raise InputError(
                "run conditions, --signals and --sensor-noise are a bag's; targets name their runs"
            )
        path = Path(args.targets)
        if not path.suffix and not path.exists():
            path = shipped_targets(args.targets)
        problem, options = targets_problem(path, args.runs, machine)
        source = f"the targets {path.name} ({', '.join(t.name for t in problem.runs)})"
    else:
        if args.runs:
            raise InputError("--runs names target runs; a bag is one run")
        signals = tuple(s.strip() for s in (args.signals or ",".join(SIGNALS)).split(",")
                        if s.strip())  # fmt: skip
        noise = sensor_noise(args.sensor_noise or "none")
        problem, options = bag_problem(args.bag, given_conditions(args), machine, signals,
                                       args.tolerance, notes, noise)  # fmt: skip
        source = f"the bag {args.bag}"
    parameters = fit_parameters(specs, params, options)
    for text in notes:
        print(f"xt28 calibrate: {text}", file=sys.stderr)
    command = "xt28 calibrate " + shlex.join(sys.argv[2:] if sys.argv[1:2] == ["calibrate"]
                                             else [])  # fmt: skip

    def note(text: str) -> None:
        print(f"xt28 calibrate: {text}", file=sys.stderr, flush=True)

    with output_folder(args.out, OUTPUTS, overwrite=args.overwrite):
        points: list[dict] = []
        try:
            with make_evaluator(args.workers, args.dask, note=note) as evaluator:
                note(f"{len(problem.tasks)} run(s) a trial, on {evaluator.where}")
                calibration = calibrate(problem, parameters, params, evaluator, settings, note,
                                        points)  # fmt: skip
        except KeyboardInterrupt:  # what was evaluated is kept
            write_points(args.out, parameters, points)
            note(f"interrupted: the {len(points)} points evaluated are in "
                 f"{args.out / 'points.csv'}")  # fmt: skip
            raise
        calibration.notes += notes
        summary = write_outputs(args.out, calibration, problem, params, source, command,
                                record_runs=not args.no_runs)  # fmt: skip
    print(summary_table(summary))
    note(f"{calibration.runs} runs in {calibration.wall_time_s:.0f} s; calibrated parameters "
         f"in {args.out / 'params.yaml'}")  # fmt: skip
    return 0


def summary_table(summary: dict) -> str:
    lines = [
        "| parameter | start | calibrated | std. error | identifiable |",
        "|---|---|---|---|---|",
    ]
    for p in summary["parameters"]:
        error = "" if p["std_error"] is None else f"{p['std_error']:.3g}"
        verdict = "yes" if p["identifiable"] else f"no: {p['why_not']}"
        lines.append(f"| {p['path']} | {p['start']:.6g} | {p['value']:.6g} | {error} | {verdict} |")
    cost = summary["cost"]
    lines.append(f"\ncost (sum r² / 2): {cost['start']:.6g} at the start, {cost['calibrated']:.6g} "
                 f"calibrated")  # fmt: skip
    return "\n".join(lines)
