"""`xt28 simulate`: one run of the XT28 over a terrain; writes metrics.json and timeseries.npz.

It lives in the umbrella package because it joins the simulator and the controllers.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import numpy as np

from xt28_control.controller import SuspensionController
from xt28_control.gains import STRATEGIES
from xt28_metrics.errors import InputError
from xt28_sim.controller import NoOpController
from xt28_sim.iso8608 import CLASS_GD_N0_M3, Iso8608Spec, generate
from xt28_sim.params import load_params
from xt28_sim.runner import RunConfig, RunResult, Simulator
from xt28_sim.suspension import KINDS
from xt28_sim.terrain_profile import TerrainProfile
from xt28_sim.test_track import load_test_track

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
    parser.add_argument("--out", type=Path, required=True, metavar="DIR")


def terrain_of(args: argparse.Namespace) -> tuple[TerrainProfile, dict]:
    """The terrain the options name, and how to describe it in the results."""
    if args.profile is not None:
        return TerrainProfile.from_csv(args.profile), {"profile": str(args.profile)}
    if args.terrain == "track":
        return load_test_track(), {"terrain": "track"}
    length = max(100.0, args.speed * args.duration + 20.0)
    spec = Iso8608Spec(length_m=length, gd_n0_m3=CLASS_GD_N0_M3[args.road_class], seed=args.seed)
    described = {"terrain": "iso8608", "class": args.road_class, "seed": args.seed}
    return generate(spec), described | {"length_m": length}


def results_json(result: RunResult, config: RunConfig, described: dict, controller: str) -> dict:
    """metrics.json: the metrics report, the run's outcome, its set-up and its parameters."""
    return result.report | {
        "status": result.status,
        "sim_time_s": result.sim_time_s,
        "wall_time_s": result.wall_time_s,
        "bump_stop_contacts": result.bump_stop_contacts,
        "wheel_lift_offs": result.wheel_lift_offs,
        "run": described
        | {
            "speed_m_s": config.speed_m_s,
            "duration_s": config.duration_s,
            "suspension": config.suspension,
            "tire": config.tire,
            "controller": controller,
        },
        "params": {
            key: {"value": value, "status": config.params.provenance[key][0]}
            for key, value in config.params.flat().items()
        },
    }


def _gains_of(controller) -> dict:
    gains = getattr(controller, "gains", None)
    return {} if gains is None else {"controller_gains": dataclasses.asdict(gains)}


def run(args: argparse.Namespace) -> int:
    params = load_params(args.params, args.set)
    terrain, described = terrain_of(args)
    config = RunConfig(
        params=params,
        terrain=terrain,
        speed_m_s=args.speed,
        duration_s=args.duration,
        suspension=args.suspension,
        tire=args.tire,
        controller=CONTROLLERS[args.controller](),
        record=not (args.no_timeseries and args.no_bag),
        gui=args.gui,
        exposure_hours=args.exposure_hours,
    )
    try:
        args.out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create {args.out}: {exc}") from None
    result = Simulator().run(config)
    (args.out / "metrics.json").write_text(
        json.dumps(results_json(result, config, described, args.controller), indent=2) + "\n"
    )
    if result.timeseries is not None and not args.no_timeseries:
        np.savez_compressed(args.out / "timeseries.npz", **result.timeseries)
    if result.timeseries is not None and not args.no_bag:
        from xt28_sim.run_bag import write_run_bag

        described_run = results_json(result, config, described, args.controller)
        write_run_bag(
            args.out / "bag",
            result.timeseries,
            params.numerics.control_steps,
            result.static_wheel_load_n,
            {"params": described_run["params"], "run": described_run["run"]}
            | _gains_of(config.controller),
            result.status,
            config.suspension,
        )
    summary = (
        f"{result.status}: {result.sim_time_s:g} s simulated in {result.wall_time_s:.1f} s, "
        f"a_v {result.report.get('a_v', float('nan')):.3f} m/s², "
        f"Nt {result.report.get('nt_n', float('nan')) / 1e3:.2f} kN -> {args.out}/metrics.json"
    )
    print(summary, file=sys.stderr)
    return 0
