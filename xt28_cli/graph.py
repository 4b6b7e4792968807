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
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import rclpy
import yaml
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from std_msgs.msg import String
from std_srvs.srv import Trigger

from xt28_cli import simulate
from xt28_control.gains import DEFAULT_GAINS
from xt28_metrics.errors import InputError
from xt28_sim.faults import SensorFaults
from xt28_sim.geometry import Geometry
from xt28_sim.replay_node import qos_of
from xt28_sim.run_bag import COMMAND_TOPICS, LATCHED_QOS
from xt28_sim.sim_node import MODES

NODES = {  # node name: module with main() and the node class
    "xt28_sim": ("xt28_sim.sim_node", "SimNode"),
    "xt28_controller": ("xt28_control.controller_node", "ControllerNode"),
    "xt28_metrics": ("xt28_metrics.metrics_node", "MetricsNode"),
    "xt28_recorder": ("xt28_sim.recorder_node", "RecorderNode"),
}


class GraphError(InputError):
    """The graph could not be brought up or did not finish."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    simulate.add_arguments(parser)
    parser.add_argument("--mode", choices=MODES, default="lockstep")
    parser.add_argument("--processes", action="store_true", help="one process per node")
    parser.add_argument("--command-timeout", type=float, default=2.0, metavar="S",
                        help="lockstep: longest wait for a command")  # fmt: skip
    parser.add_argument("--fault", action="append", default=[], metavar="NAME=VALUE",
                        help="a fault of the controller's sensors (faults.py)")  # fmt: skip
    parser.add_argument("--executor", choices=("events", "single"), default="events",
                        help="one process: the executor (events falls back to single)")  # fmt: skip


def graph_parameters(args: argparse.Namespace) -> dict[str, dict]:
    """Every node's parameters for this run, by node name."""
    options = simulate.options_of(args)
    config, _ = options.build()  # validates the run before anything starts
    commanded = args.controller != "none"
    if commanded and args.suspension not in COMMAND_TOPICS:
        raise InputError("a controller needs --suspension semi_active or active")
    if commanded and options.overrides:
        raise InputError("--set with a controller: put the values in a --params file")
    if args.gui and args.processes:
        raise InputError("--gui needs the simulator in this process (no --processes)")
    numerics = config.params.numerics
    period = numerics.physics_step_s * numerics.control_steps
    sim = (
        options.as_dict()
        | {
            "overrides": options.overrides or [""],
            "mode": args.mode,
            "controller": args.controller,
            "command_timeout_s": args.command_timeout,
            "timeseries_file": "" if args.no_timeseries else str(args.out / "timeseries.npz"),
        }
        | fault_parameters(args.fault)
    )
    static = Geometry(config.params).static_state().wheel_load_n
    parameters = {
        "xt28_sim": sim,
        "xt28_metrics": {
            "seat_rate_hz": 1.0 / numerics.physics_step_s,
            "static_wheel_load_n": [float(v) for v in static],
            "exposure_hours": options.exposure_hours,
        },
        "xt28_recorder": {
            "bag": str(args.out / "bag"),
            "suspension": options.suspension,
            "commanded": commanded,
            "custom_data": json.dumps(
                {"controller_gains": dataclasses.asdict(DEFAULT_GAINS)} if commanded else {}
            ),
        },
    }
    if commanded:
        parameters["xt28_controller"] = {
            "strategy": args.controller,
            "mode": options.suspension,
            "rate_hz": 1.0 / period,
            "watchdog_s": (1.5 if args.mode == "lockstep" else 3.0) * period,
            "lockstep": args.mode == "lockstep",
            "use_sim_time": True,
            "machine_params": options.params_file,
        }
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
    parameters = graph_parameters(args)
    simulate.make_out_dir(args.out)
    context = rclpy.Context()
    rclpy.init(context=context, args=[], domain_id=None)
    processes: list[subprocess.Popen] = []
    launcher = rclpy.create_node("xt28_launcher", context=context)
    nodes = [launcher]
    executor = None
    try:
        if args.processes:
            processes = start_processes(parameters, args.out / "graph_params.yaml")
        else:
            nodes += make_nodes(parameters, context, gui=args.gui)
        executor = make_executor(context, args.executor if not args.processes else "single")
        for node in nodes:
            executor.add_node(node)
        results = Launcher(launcher, executor, parameters).run(args.mode == "lockstep")
    finally:
        if executor is not None:
            executor.shutdown()  # it holds the nodes: without this they outlive the run in DDS
        for node in nodes:
            node.destroy_node()
        stop_processes(processes)
        rclpy.try_shutdown(context=context)
    metrics_node = results.pop("metrics_node", None)
    (args.out / "metrics_node.json").write_text(json.dumps(metrics_node, indent=2) + "\n")
    if results.get("failure") is None:
        results.pop("failure", None)
    simulate.write_outputs(args.out, results, None)
    print(simulate.summary_line(results, args.out), file=sys.stderr)
    return 0 if results["status"] != "failed" else 1


def make_nodes(parameters: dict[str, dict], context, gui: bool = False) -> list:
    import importlib

    nodes = []
    for name, values in parameters.items():
        module, cls = NODES[name]
        overrides = [Parameter(k, value=v) for k, v in values.items()]
        nodes.append(getattr(importlib.import_module(module), cls)(
            context=context, parameter_overrides=overrides))  # fmt: skip
    return nodes


def make_executor(context, kind: str):
    if kind == "events":
        try:
            from rclpy.experimental import EventsExecutor

            return EventsExecutor(context=context)
        except (ImportError, RuntimeError):
            pass
    return SingleThreadedExecutor(context=context)


def start_processes(parameters: dict[str, dict], params_file: Path) -> list[subprocess.Popen]:
    params_file.write_text(
        yaml.safe_dump({name: {"ros__parameters": v} for name, v in parameters.items()})
    )
    return [
        subprocess.Popen(
            [sys.executable, "-m", NODES[name][0], "--ros-args", "--params-file", str(params_file)],
            env=os.environ.copy(),
        )
        for name in parameters
    ]


def stop_processes(processes: list[subprocess.Popen]) -> None:
    for process in processes:
        if process.poll() is None:
            process.send_signal(signal.SIGINT)
    for process in processes:
        try:
            process.wait(timeout=10.0)
        except subprocess.TimeoutExpired:
            process.kill()


class Launcher:
    """Brings the graph up through its ROS interfaces, starts the run, collects the results."""

    def __init__(self, node, executor, parameters: dict[str, dict]) -> None:
        self.node, self.executor, self.parameters = node, executor, parameters
        self.latest: dict[str, dict] = {}
        for topic in ("sim/result", "recorder/done"):
            node.create_subscription(String, topic, lambda m, t=topic: self._got(t, m),
                                     qos_of(LATCHED_QOS.yaml()))  # fmt: skip

    def _got(self, topic: str, message: String) -> None:
        self.latest[topic] = json.loads(message.data)

    def spin_until(self, done, timeout_s: float, what: str) -> None:
        end = time.monotonic() + timeout_s
        while not done():
            if time.monotonic() > end:
                raise GraphError(f"timed out after {timeout_s:g} s waiting for {what}")
            self.executor.spin_once(timeout_sec=0.05)

    def call(self, service_type, name: str, request, timeout_s: float = 30.0):
        client = self.node.create_client(service_type, name)
        self.spin_until(client.service_is_ready, timeout_s, f"the service {name}")
        future = client.call_async(request)
        self.spin_until(future.done, timeout_s, f"an answer from {name}")
        self.node.destroy_client(client)
        return future.result()

    def trigger(self, name: str, timeout_s: float = 60.0) -> str:
        response = self.call(Trigger, name, Trigger.Request(), timeout_s)
        if not response.success:
            raise GraphError(f"{name}: {response.message}")
        return response.message

    def run(self, lockstep: bool) -> dict:
        node = self.node
        if "xt28_controller" in self.parameters:
            for transition in (Transition.TRANSITION_CONFIGURE, Transition.TRANSITION_ACTIVATE):
                request = ChangeState.Request(transition=Transition(id=transition))
                if not self.call(ChangeState, "/xt28_controller/change_state", request).success:
                    raise GraphError(f"the controller refused lifecycle transition {transition}")
        self.trigger("/xt28_sim/reset")
        sim = self.parameters["xt28_sim"]
        subscribers, publishers = node.count_subscribers, node.count_publishers
        # metrics and recorder on the seat and loads; controller and recorder on its inputs
        expected = [(subscribers, "seat/imu", 2), (subscribers, "truth/wheel_loads", 2)]
        if "xt28_controller" in self.parameters:
            command = COMMAND_TOPICS[sim["suspension"]]
            expected += [(subscribers, "arms/joint_states", 2), (publishers, command, 1),
                         (subscribers, command, 2)]  # fmt: skip
        self.spin_until(
            lambda: all(count(topic) >= n for count, topic, n in expected),
            30.0,
            "the nodes to discover each other",
        )
        self.trigger("/xt28_sim/start")
        limit = 60.0 + sim["duration_s"] * (2.0 if not lockstep else 20.0)
        self.spin_until(lambda: len(self.latest) == 2, limit, "the run and its bag")
        results = self.latest["sim/result"]
        summary = self.call(Trigger, "/xt28_metrics/summary", Trigger.Request())
        results["metrics_node"] = json.loads(summary.message) if summary.success else None
        results.pop("custom_data", None)
        results.pop("published", None)
        return results
