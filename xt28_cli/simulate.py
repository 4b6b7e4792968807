"""`xt28 simulate`: one run of the XT28 over a terrain; writes metrics.json and timeseries.npz.

It lives in the umbrella package because it joins the simulator and the controllers.
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import sys
import time
from pathlib import Path

import numpy as np

from xt28_common import json_file
from xt28_common.errors import InputError
from xt28_control.controller import SuspensionController
from xt28_control.laws import STRATEGIES
from xt28_metrics.streaming import SEAT_SIGNALS
from xt28_sim.io.output_folder import output_folder
from xt28_sim.io.run_recorder import RunBagRecorder
from xt28_sim.model.controller_interface import NoOpController
from xt28_sim.model.suspension_kinds import COMMANDED, KINDS, suspension_kind
from xt28_sim.physics.tires import tire_summaries
from xt28_sim.run.options import (
    DRIVE_CHOICES,
    TERRAINS,
    TIRES,
    RunOptions,
    bag_set_up,
    results_json,
)
from xt28_sim.run.runner import Simulator
from xt28_sim.size_budget import DISK_BYTES_PER_SIM_SECOND, check_disk
from xt28_sim.terrain.iso8608 import CLASS_GD_N0_M3

CONTROLLERS = {"none": NoOpController} | {
    name: (lambda strategy=name: SuspensionController(strategy)) for name in STRATEGIES
}
"""Controllers by name: none (no commands) and the xt28_control strategies with default gains."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    defaults = RunOptions(speed_m_s=0.0, duration_s=0.0)
    parser.add_argument(
        "--terrain", choices=TERRAINS,
        help=f"track: the shipped test track; iso8608: a generated profile (default {TERRAINS[0]})",
    )  # fmt: skip
    parser.add_argument(
        "--class", dest="road_class", choices=sorted(CLASS_GD_N0_M3),
        help=f"ISO 8608 roughness class, iso8608 only (default {defaults.road_class})",
    )  # fmt: skip
    parser.add_argument(
        "--seed", type=int, help=f"ISO 8608 terrain seed, iso8608 only (default {defaults.seed})"
    )
    for option, what in (("level", "level ground at the start"),
                         ("fade", "the roughness' fade-in after the level start")):  # fmt: skip
        parser.add_argument(
            f"--{option}",
            dest=f"{option}_m",
            type=float,
            metavar="M",
            help=f"ISO 8608: {what}, m, iso8608 only (default "
            f"{getattr(defaults, option + '_m'):g}; the metrics start once the rear wheels are "
            "past both)",
        )
    for option, what in (("height", "heights"), ("length", "lengths")):
        parser.add_argument(
            f"--obstacle-{option}-scale", dest=f"obstacle_{option}_scale", type=float,
            metavar="X", help=f"the test track's obstacle {what} times X, track only (default 1; "
            "the real track's obstacles are not public)",
        )  # fmt: skip
    parser.add_argument("--grade", type=float, default=0.0, metavar="DEG",
                        help="the terrain climbing at this grade, degrees, built up over 10 m "
                        "from just ahead of the front tyres (default 0)")  # fmt: skip
    parser.add_argument("--cross-slope", type=float, default=0.0, metavar="DEG",
                        help="the terrain tilted across, degrees (> 0: left track higher), "
                        "built up likewise (default 0)")  # fmt: skip
    parser.add_argument(
        "--profile", type=Path, metavar="FILE.csv",
        help="a measured two-track profile x,z_left,z_right in m, instead of --terrain",
    )  # fmt: skip
    parser.add_argument("--speed", type=float, required=True, metavar="M_S",
                        help="forward speed, m/s, in [0, 10] (the test track: 0.5)")  # fmt: skip
    parser.add_argument("--duration", type=float, required=True, metavar="S",
                        help="simulated time, s, at least 1 (the metrics' 1 s window)")  # fmt: skip
    parser.add_argument(
        "--suspension", choices=KINDS, default=defaults.suspension,
        help="unsuspended (arms fixed), passive, semi_active (damping command) or active (force "
        "command); default %(default)s",
    )  # fmt: skip
    parser.add_argument(
        "--controller", choices=sorted(CONTROLLERS), default="none",
        help="the control law for a semi_active or active suspension (default %(default)s: no "
        "commands)",
    )  # fmt: skip
    parser.add_argument(
        "--tire", choices=TIRES, default=defaults.tire,
        help=f"{tire_summaries()}; default %(default)s",
    )  # fmt: skip
    parser.add_argument(
        "--drive", choices=DRIVE_CHOICES, default=defaults.drive,
        help="constant_speed: forward speed held, wheels rolling free (the seed paper's "
        "condition); hub_pi: each hub motor's PI speed loop; free_rolling: no drive; default "
        "%(default)s",
    )  # fmt: skip
    parser.add_argument(
        "--seat-signal", choices=SEAT_SIGNALS, default=defaults.seat_signal,
        help="what the seat metrics weight: specific_force (a seat-pad accelerometer's, the "
        "gravity a tilted seat sees included) or translational (a multibody tool's); default "
        "%(default)s",
    )  # fmt: skip
    parser.add_argument("--params", type=Path, metavar="FILE.yaml", help="machine parameter file")
    parser.add_argument(
        "--set", action="append", default=[], metavar="KEY=VALUE", help="override a parameter"
    )
    parser.add_argument("--exposure-hours", type=float, default=8.0, metavar="H")
    parser.add_argument("--gui", action="store_true", help="watch the run in pybullet's viewer")
    parser.add_argument("--no-timeseries", action="store_true", help="no timeseries.npz")
    parser.add_argument("--no-bag", action="store_true", help="no rosbag2 MCAP bag (DIR/bag)")
    parser.add_argument(
        "--out", type=Path, metavar="DIR", help="default: bags/<run-id> (time, suspension, terrain)"
    )
    parser.add_argument(
        "--overwrite", action="store_true",
        help="--out may hold an earlier run: its outputs are removed first",
    )  # fmt: skip


def options_of(args: argparse.Namespace) -> RunOptions:
    """The run the command-line options describe; options it would ignore are refused."""
    if args.controller != "none" and not suspension_kind(args.suspension).commanded:
        raise InputError(
            f"--controller {args.controller} needs --suspension {' or '.join(COMMANDED)} "
            f"(a {args.suspension} suspension takes no commands)"
        )
    chosen = {"terrain": args.terrain, "road_class": args.road_class, "seed": args.seed,
              "level_m": args.level_m, "fade_m": args.fade_m,
              "obstacle_height_scale": args.obstacle_height_scale,
              "obstacle_length_scale": args.obstacle_length_scale}  # fmt: skip
    given = {name for name, value in chosen.items() if value is not None}
    if args.profile:
        given.add("profile")
    options = RunOptions(
        speed_m_s=args.speed,
        duration_s=args.duration,
        **{name: chosen[name] for name in given - {"profile"}},
        profile=str(args.profile) if args.profile else "",
        suspension=args.suspension,
        tire=args.tire,
        drive=args.drive,
        seat_signal=args.seat_signal,
        grade_deg=args.grade,
        cross_slope_deg=args.cross_slope,
        params_file=str(args.params) if args.params else "",
        overrides=list(args.set),
        exposure_hours=args.exposure_hours,
    )
    return options.check_applicable(given)


def out_dir(args: argparse.Namespace, options: RunOptions) -> Path:
    """--out, or bags/<run-id>: UTC time, suspension, terrain and a hash of the options."""
    if args.out is not None:
        return args.out
    digest = hashlib.sha1(json.dumps(options.as_dict(), sort_keys=True).encode()).hexdigest()
    stamp = time.strftime("%Y%m%d-%H%M%S", time.gmtime())
    return Path("bags") / f"{stamp}-{options.suspension}-{options.terrain}-{digest[:6]}"


def write_outputs(out: Path, results: dict, timeseries: dict | None) -> None:
    """metrics.json and, if recorded, timeseries.npz."""
    (out / "metrics.json").write_text(json_file.dumps(results, indent=2) + "\n")
    if timeseries is not None:
        np.savez_compressed(out / "timeseries.npz", **timeseries)


def summary_line(results: dict, out: Path) -> str:
    head = f"{results['status']}: {results['sim_time_s']:g} s simulated in "
    head += f"{results['wall_time_s']:.1f} s"
    if results.get("compile_time_s"):
        head += f" (after {results['compile_time_s']:.1f} s compiling, once on this machine)"
    if results.get("a_v") is None:
        return f"{head}, {results.get('error', 'no metrics')} -> {out}/metrics.json"
    return (
        f"{head}, a_v {results['a_v']:.3f} m/s², Nt {results['nt_n'] / 1e3:.2f} kN "
        f"-> {out}/metrics.json"
    )


def gains_of(controller) -> dict:
    gains = getattr(controller, "gains", None)
    return {} if gains is None else dataclasses.asdict(gains)


def run(args: argparse.Namespace) -> int:
    controller = CONTROLLERS[args.controller]()
    options = options_of(args)
    args.out = out_dir(args, options)
    config, described = options.build(
        controller=controller, record=not args.no_timeseries, gui=args.gui
    )
    recorded = (not args.no_bag) + (not args.no_timeseries)
    check_disk(0.5 * recorded * DISK_BYTES_PER_SIM_SECOND * options.duration_s, args.out,
               f"a run of {options.duration_s:g} s")  # fmt: skip
    with output_folder(args.out, overwrite=args.overwrite):
        recorder = None
        if not args.no_bag:
            set_up = bag_set_up(config, described, args.controller, gains_of(controller))
            recorder = RunBagRecorder(args.out / "bag", set_up)
        try:
            result = Simulator().run(config, recorder)
        except KeyboardInterrupt as exc:  # the bag is closed; the metrics so far, marked
            write_outputs(args.out, results_json(exc.result, config, described, args.controller),
                          exc.result.timeseries)  # fmt: skip
            raise
        results = results_json(result, config, described, args.controller)
        write_outputs(args.out, results, result.timeseries)
    print(summary_line(results, args.out), file=sys.stderr)
    return 0
