"""`xt28 run`: one run in the ROS 2 node graph (simulator, controller, metrics, recorder nodes).

Same options and outputs as `xt28 simulate` (metrics.json, timeseries.npz, DIR/bag), plus the
metrics node's own summary (metrics_node.json). `--mode lockstep` (default) co-simulates
deterministically, `--mode realtime` paces the simulator to the wall clock with the controller
on its own timer. All nodes run in this process on one executor (the EventsExecutor where it
works, else the single-threaded one), or with `--processes` each node in a process of its own,
set up from one parameter file (DIR/graph_params.yaml). A launcher node drives them through
their interfaces only: lifecycle transitions, the simulator's ~/reset and ~/start, sim/result,
recorder/done and the metrics node's ~/summary.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

from xt28_cli import simulate
from xt28_common import json_file
from xt28_common.errors import InputError
from xt28_common.params_files import node_parameters
from xt28_control.gains import DEFAULT_GAINS
from xt28_control.triggers import TRIGGERS, answers_each_sample
from xt28_sim.io.output_folder import output_folder
from xt28_sim.run.faults import SensorFaults
from xt28_sim.run.options import PACINGS, RunOptions
from xt28_sim.run.run_status import RunStatus

RUN_OPTIONS = {f.name for f in dataclasses.fields(RunOptions)}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    simulate.add_arguments(parser, require=False)
    parser.add_argument("--mode", choices=PACINGS, help="lockstep (the default) or realtime")
    parser.add_argument(
        "--params-file", action="append", default=[], type=Path, metavar="FILE",
        dest="ros_params_files",
        help="a ROS 2 params file, as the launch file passes (config/*.yaml; not the machine "
        "file, --params): its values serve where no option is given (repeatable; later files "
        "win)",
    )  # fmt: skip
    parser.add_argument("--trigger", choices=TRIGGERS,
                        help="realtime: what starts the controller's update: " + "; ".join(
                            f"{k}: {v}" for k, v in TRIGGERS.items()) + " (default timer; in "
                        "lockstep each sample is answered at once)")  # fmt: skip
    parser.add_argument("--processes", action="store_true", help="one process per node")
    parser.add_argument("--command-timeout", type=float, default=2.0, metavar="S",
                        help="lockstep: longest wait for a command")  # fmt: skip
    parser.add_argument("--max-late-fraction", type=float, default=0.25, metavar="F",
                        help="realtime: late and missing answers (share of the steps) past "
                        "which the run is degraded (default %(default)s)")  # fmt: skip
    parser.add_argument("--fault", action="append", default=[], metavar="NAME=VALUE",
                        help="a fault of the controller's sensors (faults.py)")  # fmt: skip
    parser.add_argument("--executor", choices=("events", "single"), default="events",
                        help="one process: the executor (events falls back to single)")  # fmt: skip
    parser.add_argument("--can", choices=CAN_INTERFACES, metavar="INTERFACE",
                        help="run the controller behind the machine's CAN bus: the simulator's "
                        "side puts the sensors on it and takes the commands off it "
                        "(can_plant_node), the controller's side bridges it to the controller "
                        "(can_bridge_node), over python-can's virtual bus (the graph in one "
                        "process)")  # fmt: skip
    parser.add_argument("--namespace", metavar="NS",
                        help="the graph's ROS namespace (default: a fresh /xt28_<hex>, so that "
                        "graphs on one domain stay apart; choose one to reach the graph from "
                        "outside, e.g. hardware in the loop)")  # fmt: skip


CAN_INTERFACES = ("virtual",)
"""The buses a graph can run through: python-can's virtual bus, the graph in one process on the
EventsExecutor. The bridge stamps a step by its clock as the step's frames complete; only there
has the simulator's /clock for that step surely come in first. On the SingleThreadedExecutor,
or between processes (udp_multicast), the two race in lockstep: measured once (2026-12-23), a
3 s semi-active run came out 7 % and 23 % off the direct graph's a_v."""


MACHINE_SIDE = "machine"
"""The namespace, inside the graph's, of the nodes behind the bus: the controller and its
bridge reach the rest only over the bus."""
CAN_REACTION_S = 0.012
"""The CAN bridge's and the valve controller's own watchdogs in real time: three periods."""

LAUNCHER_OWNED = {
    "xt28_sim": ("autostart", "expected_subscribers", "timeseries_file"),
    "xt28_recorder": ("bag",),
}
"""What a params file sets that `xt28 run` does itself (it starts the run, --out names the bag)."""
DERIVED = {
    "xt28_recorder": ("suspension", "commanded", "lockstep", "window_from_s"),
    "xt28_metrics": ("window_from_s",),
    "xt28_controller": ("strategy", "suspension", "params_file", "overrides", "use_sim_time",
                        "lockstep", "rate_hz", "watchdog_s", "arrival_timeout_s"),
}  # fmt: skip
"""What follows from the run: a params file may set it only to the value the run gives it."""


def graph_parameters(args: argparse.Namespace, namespace: str) -> dict[str, dict]:
    """Every node's parameters for this run, by node name (sets `args.out` if not given): the
    options, over the params files' values, over the defaults."""
    files = args.ros_params_files
    sim_file = node_parameters(files, "xt28_sim")
    base = {k: v for k, v in sim_file.items() if k in RUN_OPTIONS}
    if "overrides" in base:  # a params file's [""] is none, as the nodes take it
        base["overrides"] = [o for o in base["overrides"] if o]
    options = simulate.options_of(args, base)
    args.controller = (
        sim_file.get("controller", "none") if args.controller == "none" else args.controller
    )
    args.mode = args.mode or sim_file.get("mode", "lockstep")
    if args.mode not in PACINGS:
        raise InputError(f"mode must be one of {PACINGS}, got {args.mode!r}")
    args.out = simulate.out_dir(args, options)
    config, _ = options.build()  # validates the run before anything starts
    commanded = args.controller != "none"
    if args.rate != 1.0:
        raise InputError("--rate paces `xt28 simulate`; a graph keeps its own pace "
                         "(--mode realtime: the wall clock's)")  # fmt: skip
    if args.gui and args.processes:
        raise InputError("--gui needs the simulator in this process (no --processes)")
    if args.trigger and (args.mode == "lockstep" or not commanded):
        raise InputError("--trigger is the controller's in real time: give --mode realtime "
                         "and --controller")  # fmt: skip
    if args.can and not commanded:
        raise InputError("--can puts a controller behind the bus: give --controller too")
    if args.can and (args.processes or args.executor != "events"):
        raise InputError("--can virtual needs the graph in one process on the events executor "
                         "(no --processes, no --executor single): the bridge's stamps race "
                         "/clock otherwise")  # fmt: skip
    numerics = config.params.numerics
    period = numerics.physics_step_s * numerics.control_steps
    sim = (
        options.node_parameters()
        | {
            "mode": args.mode,
            "controller": args.controller,
            "command_timeout_s": args.command_timeout,
            "max_late_fraction": args.max_late_fraction,
            "timeseries_file": "" if args.no_timeseries else str(args.out / "timeseries.npz"),
            "gui": bool(args.gui),
        }
        | fault_parameters(args.fault)
    )
    metrics = {
        "exposure_hours": options.exposure_hours,
        "seat_signal": options.seat_signal,
        "window_from_s": config.metrics_from_s(),
    }
    parameters = {
        "xt28_sim": sim,
        "xt28_metrics": metrics,
        "xt28_recorder": {
            **metrics,
            "bag": str(args.out / "bag"),
            "suspension": options.suspension,
            "commanded": commanded,
            "lockstep": args.mode == "lockstep",
            "foxglove_port": -1 if args.foxglove is None else args.foxglove,
            "custom_data": json.dumps(
                {"controller_gains": dataclasses.asdict(DEFAULT_GAINS)} if commanded else {}
            ),
        },
    }
    if commanded:
        from xt28_sim.ros.graph_launcher import controller_clock  # rclpy only

        parameters["xt28_controller"] = {
            "strategy": args.controller,
            "suspension": options.suspension,
            "params_file": options.params_file,
            "overrides": options.overrides or [""],
        } | controller_clock(period, args.mode == "lockstep")
        # in real time the controller's own timer starts its updates, or each sample (--trigger)
        parameters["xt28_controller"]["lockstep"] = args.mode == "lockstep" or answers_each_sample(
            args.trigger or "timer"
        )
    if args.can:
        parameters |= can_parameters(args, options, parameters["xt28_controller"], namespace)
    return with_params_files(parameters, files)


def can_parameters(args: argparse.Namespace, options: RunOptions, controller: dict,
                   namespace: str) -> dict:  # fmt: skip
    """The two ends of the bus: the simulator's (the machine's sensors and valve controller)
    and the controller's (its bridge, on the controller's clock and, in lockstep, with the
    controller's own patience, since the simulator pauses between steps)."""
    lockstep = args.mode == "lockstep"
    bus = {"interface": args.can, "channel": namespace,  # graphs in one process stay apart
           "suspension": options.suspension, "params_file": options.params_file,
           "overrides": options.overrides or [""]}  # fmt: skip
    timeout = controller["arrival_timeout_s"] if lockstep else CAN_REACTION_S
    bridge = bus | {"timeout_s": timeout, "use_sim_time": True}
    return {
        "xt28_can_plant": bus | {"valve_timeout_s": 0.0 if lockstep else CAN_REACTION_S},
        "xt28_can_bridge": bridge,
    }


def with_params_files(parameters: dict[str, dict], files: list[Path]) -> dict[str, dict]:
    """The nodes' parameters with what the params files set for them: the run's own (the
    options', over the files') stay; a derived value that the files set otherwise is refused."""
    for node, values in parameters.items():
        given = node_parameters(files, node)
        for name in DERIVED.get(node, ()):
            if name in given and name in values and given[name] != values[name]:
                raise InputError(f"{node}.{name} is {given[name]!r} in the params files, but "
                                 f"this run gives it {values[name]!r}")  # fmt: skip
        owned = (*LAUNCHER_OWNED.get(node, ()), *DERIVED.get(node, ()))
        parameters[node] = {k: v for k, v in given.items() if k not in owned} | values
    return parameters


def fault_parameters(settings: list[str]) -> dict[str, object]:
    """`--fault NAME=VALUE` as the simulator node's faults.* parameters, checked."""
    kinds = {f.name: type(f.default) for f in dataclasses.fields(SensorFaults)}
    values = {}
    for setting in settings:
        name, _, text = setting.partition("=")
        if name not in kinds:
            raise InputError(f"--fault {setting}: no fault {name!r} ({', '.join(kinds)})")
        try:
            values[name] = kinds[name](text)
        except ValueError:
            raise InputError(
                f"--fault {setting}: {text!r} is not a {kinds[name].__name__}"
            ) from None
    SensorFaults(**values).validated()
    return {f"faults.{name}": value for name, value in values.items()}


def run(args: argparse.Namespace) -> int:
    from xt28_sim.ros.graph_launcher import (  # rclpy only
        checked_namespace,
        run_graph,
        unique_namespace,
    )

    namespace = checked_namespace(args.namespace) if args.namespace else unique_namespace()
    parameters = graph_parameters(args, namespace)
    with output_folder(args.out, overwrite=args.overwrite):
        print(f"xt28 run: graph in namespace {namespace}", file=sys.stderr)
        inner = dict.fromkeys(("xt28_controller", "xt28_can_bridge"), MACHINE_SIDE)
        results = run_graph(parameters, args.out, args.processes, args.executor,
                            args.mode == "lockstep", namespace,
                            inner if args.can else None)  # fmt: skip
        metrics_node = results.pop("metrics_node", None)
        (args.out / "metrics_node.json").write_text(json_file.dumps(metrics_node, indent=2) + "\n")
        if results.get("failure") is None:
            results.pop("failure", None)
        simulate.write_outputs(args.out, results, None)
    print(simulate.summary_line(results, args.out), file=sys.stderr)
    return 0 if results["status"] != RunStatus.FAILED else 1
