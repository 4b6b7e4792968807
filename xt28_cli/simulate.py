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

from xt28_control.controller import SuspensionController
from xt28_control.gains import STRATEGIES
from xt28_metrics.errors import InputError
from xt28_sim.controller import NoOpController
from xt28_sim.iso8608 import CLASS_GD_N0_M3
from xt28_sim.run_bag import RunBagRecorder
from xt28_sim.run_options import RunOptions, bag_set_up, results_json
from xt28_sim.runner import Simulator
from xt28_sim.suspension import KINDS

CONTROLLERS = {"none": NoOpController} | {
    name: (lambda strategy=name: SuspensionController(strategy)) for name in STRATEGIES
}
"""Controllers by name: none (no commands) and the xt28_control strategies with default gains."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--terrain", choices=("track", "iso8608"), default="track")
    parser.add_argument("--class", dest="road_class", choices=sorted(CLASS_GD_N0_M3), default="F")
    parser.add_argument("--seed", type=int, default=0, help="ISO 8608 terrain seed")
    parser.add_argument(
        "--profile", type=Path, metavar="FILE.csv", help="measured x,z_left,z_right"
    )
    parser.add_argument("--speed", type=float, required=True, metavar="M_S")
    parser.add_argument("--duration", type=float, required=True, metavar="S")
    parser.add_argument("--suspension", choices=KINDS, default="passive")
    parser.add_argument("--controller", choices=sorted(CONTROLLERS), default="none")
    parser.add_argument("--tire", choices=("point", "enveloping"), default="point")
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


def options_of(args: argparse.Namespace) -> RunOptions:
    """The run the command-line options describe."""
    return RunOptions(
        speed_m_s=args.speed,
        duration_s=args.duration,
        terrain=args.terrain,
        road_class=args.road_class,
        seed=args.seed,
        profile=str(args.profile) if args.profile else "",
        suspension=args.suspension,
        tire=args.tire,
        params_file=str(args.params) if args.params else "",
        overrides=list(args.set),
        exposure_hours=args.exposure_hours,
    )


def out_dir(args: argparse.Namespace, options: RunOptions) -> Path:
    """--out, or bags/<run-id>: UTC time, suspension, terrain and a hash of the options."""
    if args.out is not None:
        return args.out
    digest = hashlib.sha1(json.dumps(options.as_dict(), sort_keys=True).encode()).hexdigest()
    stamp = time.strftime("%Y%m%d-%H%M%S", time.gmtime())
    return Path("bags") / f"{stamp}-{options.suspension}-{options.terrain}-{digest[:6]}"


def make_out_dir(out: Path) -> None:
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create {out}: {exc}") from None


def write_outputs(out: Path, results: dict, timeseries: dict | None) -> None:
    """metrics.json and, if recorded, timeseries.npz."""
    (out / "metrics.json").write_text(json.dumps(results, indent=2) + "\n")
    if timeseries is not None:
        np.savez_compressed(out / "timeseries.npz", **timeseries)


def summary_line(results: dict, out: Path) -> str:
    return (
        f"{results['status']}: {results['sim_time_s']:g} s simulated in "
        f"{results['wall_time_s']:.1f} s, a_v {results.get('a_v') or float('nan'):.3f} m/s², "
        f"Nt {(results.get('nt_n') or float('nan')) / 1e3:.2f} kN -> {out}/metrics.json"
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
    make_out_dir(args.out)
    recorder = None
    if not args.no_bag:
        set_up = bag_set_up(config, described, args.controller, gains_of(controller))
        recorder = RunBagRecorder(args.out / "bag", set_up)
    result = Simulator().run(config, recorder)
    results = results_json(result, config, described, args.controller)
    write_outputs(args.out, results, result.timeseries)
    print(summary_line(results, args.out), file=sys.stderr)
    return 0
