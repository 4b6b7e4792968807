"""The node graph of a run: its nodes in this process or one process each, and a launcher node
that drives them through their interfaces only (`xt28 run`, and the optimiser's graph mode).

Every graph lives in a namespace of its own (a fresh `/xt28_<hex>` unless one is chosen), its
/clock included (remapped into it), so graphs on one ROS domain never see each other's nodes,
topics or services. Node processes die with their launcher: the kernel sends them SIGTERM when
it ends, however it ends (SIGKILL included), and they close what they write.

The nodes are found by node name among the package's registered graph nodes (the `xt28.nodes`
entry points of setup.py), so this module imports none of them (nor the controller package):
it loads a node's class when it composes the graph in process, and starts its module when the
graph runs one process per node."""

from __future__ import annotations

import ctypes
import json
import os
import signal
import subprocess
import sys
import time
import uuid
from collections.abc import Mapping
from dataclasses import dataclass
from importlib.metadata import EntryPoint, entry_points
from pathlib import Path

import rclpy
import yaml
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetState
from rcl_interfaces.srv import SetParametersAtomically
from rclpy.exceptions import InvalidNamespaceException
from rclpy.parameter import Parameter
from rclpy.task import Future
from rclpy.validate_namespace import validate_namespace
from std_msgs.msg import String
from std_srvs.srv import Trigger

from xt28_common import topics
from xt28_common.errors import InputError
from xt28_common.interrupts import deferred
from xt28_common.ros.contract import qos_profile
from xt28_common.ros.executors import make_executor

NODE_GROUP = "xt28.nodes"
"""The entry-point group of the nodes a graph may hold (node name = module:class)."""
DISCOVERY_TIMEOUT_S = 30.0
"""Longest wait for the nodes to discover each other before a run starts."""
RESEND_S = 5.0
"""A call that may be repeated is sent again when unanswered this long: a server's first
response is lost when its response writer has not yet discovered the client's reader (the
request path can match first; Fast DDS waits 100 ms, then drops the response: "failed to send
response (timeout)", ros2/ros2#1253)."""
SLICE_S = 0.01
"""The launcher spins the graph in slices this long, the executor's own loop in each (each
event handed back to Python cost about 10 µs more: bench/messages.py), and checks between."""
LOCKSTEP_ARRIVAL_TIMEOUT_S = 10.0
"""The controller's arrival watchdog in lockstep co-simulation: the simulator pauses between
steps as long as its work takes (a block's messages, a slow machine), which is no fault."""


class GraphError(InputError):
    """The graph could not be brought up or did not finish."""


def unique_namespace() -> str:
    """A namespace no other graph on the domain uses."""
    return f"/xt28_{uuid.uuid4().hex[:10]}"


def checked_namespace(namespace: str) -> str:
    """An absolute ROS namespace (`xt28` becomes `/xt28`), or a clear error."""
    absolute = "/" + namespace.strip("/") if namespace.strip("/") else "/"
    try:
        validate_namespace(absolute)
    except InvalidNamespaceException as exc:
        raise InputError(f"--namespace {namespace!r} is not a ROS namespace: {exc}") from None
    if absolute == "/":
        raise InputError("--namespace: a graph needs a namespace of its own, not '/'")
    return absolute


def remappings(namespace: str, inner: str = "") -> list[str]:
    """ROS arguments that put a node into `namespace` (or its `inner` namespace: the nodes
    behind a CAN bus) and its /clock into `namespace`."""
    return ["-r", f"__ns:={node_namespace(namespace, inner)}", "-r",
            f"/clock:={namespace}/clock"]  # fmt: skip


def node_namespace(namespace: str, inner: str = "") -> str:
    return f"{namespace}/{inner}" if inner else namespace


def run_graph(parameters: dict[str, dict], out: Path, processes: bool, executor_kind: str,
              lockstep: bool, namespace: str,
              inner: Mapping[str, str] | None = None) -> dict:  # fmt: skip
    """Run the graph once; the simulator's results with the metrics node's summary. `inner`
    puts nodes (by name) into a namespace inside the graph's (`xt28 run --can`: the controller
    and its bridge, which reach the rest only over the bus)."""
    inner = dict(inner or {})
    context = rclpy.Context()
    rclpy.init(context=context, args=[])
    children: dict[str, subprocess.Popen] = {}
    launcher = rclpy.create_node("xt28_launcher", context=context, namespace=namespace)
    nodes = [launcher]
    executor = None
    try:
        if processes:
            children = start_processes(parameters, out / "graph_params.yaml", namespace,
                                       inner=inner)  # fmt: skip
        else:
            nodes += make_nodes(parameters, context, namespace, inner)
        executor = make_executor(executor_kind if not processes else "single", context)
        for node in nodes:
            executor.add_node(node)
        return Launcher(launcher, executor, parameters, namespace, children, inner).run(lockstep)
    finally:
        if executor is not None:
            executor.shutdown()  # it holds the nodes: without this they outlive the run in DDS
        for node in nodes:
            node.destroy_node()
        stop_processes(children)
        rclpy.try_shutdown(context=context)


def controller_clock(control_period_s: float, lockstep: bool) -> dict:
    """The controller node's clock settings in a graph: sim time, the simulator's control rate
    and, in lockstep, a watchdog of 1.5 periods of sim time (which advances by whole steps) and
    one that lets the simulator pause (`LOCKSTEP_ARRIVAL_TIMEOUT_S`); in real time its
    defaults, as on the machine."""
    settings = {"use_sim_time": True, "lockstep": lockstep, "rate_hz": 1.0 / control_period_s}
    if lockstep:
        settings |= {"watchdog_s": 1.5 * control_period_s,
                     "arrival_timeout_s": LOCKSTEP_ARRIVAL_TIMEOUT_S}  # fmt: skip
    return settings


def graph_node(name: str) -> EntryPoint:
    """The registered node called `name`."""
    found = entry_points(group=NODE_GROUP, name=name)
    if not found:
        registered = ", ".join(sorted(e.name for e in entry_points(group=NODE_GROUP)))
        raise GraphError(f"no graph node {name!r} is registered ({NODE_GROUP} entry points: "
                         f"{registered or 'none; reinstall xt28'})")  # fmt: skip
    return next(iter(found))


def make_nodes(parameters: dict[str, dict], context, namespace: str,
               inner: Mapping[str, str] | None = None) -> list:  # fmt: skip
    inner = inner or {}
    nodes = []
    for name, values in parameters.items():
        overrides = [Parameter(k, value=v) for k, v in values.items()]
        nodes.append(graph_node(name).load()(
            context=context, parameter_overrides=overrides,
            cli_args=["--ros-args", *remappings(namespace, inner.get(name, ""))]))  # fmt: skip
    return nodes


class _PlainDumper(yaml.SafeDumper):
    """No YAML anchors and aliases: rcl's parameter-file parser refuses them."""

    def ignore_aliases(self, data) -> bool:
        return True


@dataclass(frozen=True)
class ProcessOptions:
    """How a node's process runs: its executor, the CPUs it may use (empty: any) and a
    SCHED_FIFO priority (0: the default scheduler), as a real-time target would run it."""

    executor: str = "single"
    cpus: frozenset[int] = frozenset()
    fifo_priority: int = 0


def start_processes(
    parameters: dict[str, dict], params_file: Path, namespace: str,
    options: Mapping[str, ProcessOptions] | None = None, inner: Mapping[str, str] | None = None,
) -> dict[str, subprocess.Popen]:  # fmt: skip
    options, inner = options or {}, inner or {}
    document = {f"{node_namespace(namespace, inner.get(name, ''))}/{name}": {"ros__parameters": v}
                for name, v in parameters.items()}  # fmt: skip
    params_file.write_text(yaml.dump(document, Dumper=_PlainDumper))
    started = {}
    for name in parameters:
        how = options.get(name, ProcessOptions())
        executor = ["--executor", how.executor] if how.executor != "single" else []
        arguments = ["--ros-args", *remappings(namespace, inner.get(name, "")), "--params-file",
                     str(params_file)]  # fmt: skip
        started[name] = subprocess.Popen(
            [sys.executable, "-m", graph_node(name).module, *executor, *arguments],
            env=os.environ.copy(), preexec_fn=lambda how=how: _in_child(how))  # fmt: skip
    return started


def _in_child(how: ProcessOptions) -> None:
    """In a node process before it starts: SIGTERM when the launcher ends (Linux), and the
    CPUs and scheduling asked for."""
    if sys.platform.startswith("linux"):
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    if how.cpus:
        os.sched_setaffinity(0, how.cpus)
    if how.fifo_priority:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(how.fifo_priority))


def stop_processes(processes: dict[str, subprocess.Popen]) -> None:
    for process in processes.values():
        if process.poll() is None:
            process.send_signal(signal.SIGINT)
    for process in processes.values():
        try:
            process.wait(timeout=10.0)
        except subprocess.TimeoutExpired:
            process.kill()


class Launcher:
    """Brings the graph up through its ROS interfaces, starts the run, collects the results."""

    def __init__(self, node, executor, parameters: dict[str, dict], namespace: str,
                 processes: dict[str, subprocess.Popen] | None = None,
                 inner: Mapping[str, str] | None = None) -> None:  # fmt: skip
        self.node, self.executor, self.parameters = node, executor, parameters
        self.namespace = namespace
        self.inner = dict(inner or {})
        self.processes = processes or {}
        self._never = Future()
        """What a slice of spinning waits on when nothing completes it early."""
        self._clients: dict[str, object] = {}
        self.latest: dict[str, dict] = {}
        for topic in (topics.SIM_RESULT, topics.RECORDER_DONE):
            node.create_subscription(String, self.name(topic.name),
                                     lambda m, t=topic.name: self._got(t, m),
                                     qos_profile(topic.qos))  # fmt: skip

    def name(self, relative: str) -> str:
        """The graph's absolute name of a topic, a node or a service (a node's, or its
        service's, in the node's inner namespace where it has one)."""
        inner = self.inner.get(relative.split("/", 1)[0], "")
        return f"{node_namespace(self.namespace, inner)}/{relative}"

    def _got(self, topic: str, message: String) -> None:
        self.latest[topic] = json.loads(message.data)

    def spin_until(self, done, timeout_s: float, what: str, future: Future | None = None) -> None:
        """Spin until `done()` (checked every `SLICE_S`, and at once when `future`, if given,
        completes)."""
        end = time.monotonic() + timeout_s
        while not done():
            if time.monotonic() > end:
                raise GraphError(f"timed out after {timeout_s:g} s waiting for {what}")
            for name, process in self.processes.items():
                if process.poll() is not None:
                    raise GraphError(f"the {name} process exited ({process.returncode}) while "
                                     f"waiting for {what}; its error is above")  # fmt: skip
            with deferred():  # a stop signal lands between slices, never inside a callback
                self.executor.spin_until_future_complete(future or self._never,
                                                         timeout_sec=SLICE_S)  # fmt: skip

    def call(self, service_type, relative: str, request, timeout_s: float = 30.0,
             idempotent: bool = False):  # fmt: skip
        """The service's answer; an `idempotent` request (one that may be repeated) is sent
        again every `RESEND_S` while unanswered."""
        name = self.name(relative)
        client = self._clients.get(name)
        if client is None:
            client = self._clients[name] = self.node.create_client(service_type, name)
        self.spin_until(client.service_is_ready, timeout_s, f"the service {name}")
        end = time.monotonic() + timeout_s
        while True:
            future = client.call_async(request)
            resend = min(end, time.monotonic() + RESEND_S) if idempotent else end
            left = end - time.monotonic()
            self.spin_until(lambda f=future, r=resend: f.done() or time.monotonic() > r, left,
                            f"an answer from {name}", future)  # fmt: skip
            if future.done():
                return future.result()
            client.remove_pending_request(future)
            if time.monotonic() > end:
                raise GraphError(f"timed out after {timeout_s:g} s waiting for an answer "
                                 f"from {name}")  # fmt: skip

    def set_parameters(self, node: str, values: dict) -> None:
        """Set a node's parameters at once (its validation refuses them all, with the reason)."""
        request = SetParametersAtomically.Request(
            parameters=[Parameter(k, value=v).to_parameter_msg() for k, v in values.items()]
        )
        name = f"{node}/set_parameters_atomically"
        result = self.call(SetParametersAtomically, name, request, idempotent=True).result
        if not result.successful:
            raise GraphError(f"{node} refused the parameters: {result.reason}")

    def transition(self, node: str, *transitions: int) -> None:
        for transition in transitions:
            request = ChangeState.Request(transition=Transition(id=transition))
            if not self.call(ChangeState, f"{node}/change_state", request).success:
                raise GraphError(f"{node} refused lifecycle transition {transition}")

    def lifecycle_state(self, node: str) -> str:
        answer = self.call(GetState, f"{node}/get_state", GetState.Request(), idempotent=True)
        return answer.current_state.label

    def trigger(self, name: str, timeout_s: float = 60.0, idempotent: bool = False) -> str:
        response = self.call(Trigger, name, Trigger.Request(), timeout_s, idempotent)
        if not response.success:
            raise GraphError(f"{name}: {response.message}")
        return response.message

    def start_run(self, commanded: bool, metrics: bool) -> None:
        """`~/start` once the nodes have discovered each other: the simulator is told which
        subscribers to expect (the recorder's, the metrics node's, the controller's) and refuses
        to start until it sees them and the controller's publisher, the recorder says it is ready
        once it sees a publisher on each of the run's topics; both are asked again meanwhile."""
        expected = dict.fromkeys((t.name for t in topics.PUBLISHED), 1)  # the recorder
        if metrics:
            for topic in (topics.SEAT_IMU, topics.WHEEL_LOADS, topics.STATIC_WHEEL_LOADS):
                expected[topic.name] += 1
        if commanded:
            for topic in (topics.CHASSIS_IMU, topics.ARM_STATES):
                expected[topic.name] += 1
        self.set_parameters(
            "xt28_sim", {"expected_subscribers": [f"{k}={n}" for k, n in expected.items()]}
        )
        end = time.monotonic() + DISCOVERY_TIMEOUT_S
        for service in ("xt28_recorder/ready", "xt28_sim/start"):
            ready = service == "xt28_recorder/ready"  # asking again changes nothing
            while not (response := self.call(Trigger, service, Trigger.Request(),
                                             idempotent=ready)).success:  # fmt: skip
                if not response.message.startswith(topics.NOT_CONNECTED) or time.monotonic() > end:
                    raise GraphError(f"{service}: {response.message}")
                pause = time.monotonic() + 0.05
                self.spin_until(lambda p=pause: time.monotonic() > p, 1.0, "a pause")

    def run(self, lockstep: bool) -> dict:
        if "xt28_can_bridge" in self.parameters:  # the bus first: the controller's sensors
            self.transition("xt28_can_bridge", Transition.TRANSITION_CONFIGURE,
                            Transition.TRANSITION_ACTIVATE)  # fmt: skip
        if "xt28_controller" in self.parameters:
            self.transition("xt28_controller", Transition.TRANSITION_CONFIGURE,
                            Transition.TRANSITION_ACTIVATE)  # fmt: skip
        self.trigger("xt28_sim/reset", idempotent=True)  # before a start, a rebuild
        sim = self.parameters["xt28_sim"]
        commanded = "xt28_controller" in self.parameters
        self.start_run(commanded, metrics=True)
        limit = 60.0 + sim["duration_s"] * (2.0 if not lockstep else 20.0)
        self.spin_until(lambda: len(self.latest) == 2, limit, "the run and its bag")
        results = self.latest[topics.SIM_RESULT.name]
        summary = self.call(Trigger, "xt28_metrics/summary", Trigger.Request(), idempotent=True)
        results["metrics_node"] = json.loads(summary.message) if summary.success else None
        results.pop("custom_data", None)
        results.pop("published", None)
        return results
