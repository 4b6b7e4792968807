"""The `main()` of every xt28 node: `--help`, init, spin until SIGINT or SIGTERM, shut down cleanly.

SIGINT and SIGTERM are caught in Python (`interrupts`), not by rclpy: a signal that lands while
a callback runs is held until the callback is done, then the spin ends (within
`SIGNAL_LATENCY_S`), the node is destroyed, which closes whatever it writes, and the process
exits 0 without a traceback. (rclpy's own handlers shut the context down under a running
callback: the callback then failed half way, and destroying its node could wait for ever on the
handle it still held.) `--help` (or `-h`) before any `--ros-args` prints the
node's usage, its module's description (topics, services) and its parameters with their
defaults and descriptions, read from a node built with discovery off, and exits. A start-up
parameter the node refuses (out of its range, of the wrong type, unknown choice) ends it with
`<program>: error: ...` and exit status 2, not a traceback. `--executor events` (before
`--ros-args`) spins it on rclpy's EventsExecutor instead of the SingleThreadedExecutor.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Sequence

import rclpy
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from xt28_common.errors import InputError
from xt28_common.interrupts import deferred, raise_on_stop_signals
from xt28_common.ros.executors import EXECUTORS, make_executor

HELP_FLAGS = ("-h", "--help")
SIGNAL_LATENCY_S = 0.1
"""Longest wait of the spin, so a stop signal is acted on within this."""


def wants_help(args: Sequence[str]) -> bool:
    """`--help` among the arguments before `--ros-args` (ROS's own arguments come after)."""
    return any(a in HELP_FLAGS for a in own_arguments(args))


def node_help(make_node: Callable[..., Node], program: str, description: str) -> str:
    """Usage, description and parameters of the node `make_node` builds (no traffic: discovery
    is off and the node is destroyed at once)."""
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "OFF"
    context = rclpy.Context()
    rclpy.init(context=context, args=[])
    try:
        node = make_node(context=context, start_parameter_services=False, enable_rosout=False)
        names = sorted(node.list_parameters([], 0).names)
        rows = []
        for name in names:
            value = node.get_parameter(name).value
            text = node.describe_parameter(name).description
            rows.append(f"  {name} (default {value!r}){': ' + text if text else ''}")
        fqn = node.get_fully_qualified_name()
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
    usage = (
        f"usage: {program} [-h] [--executor {{{','.join(EXECUTORS)}}}] [--ros-args -p "
        f"NAME:=VALUE ... --params-file FILE -r __ns:=/NAMESPACE]"
    )
    return "\n".join([usage, "", description.strip(), "", f"node {fqn}; parameters:", *rows, ""])


def own_arguments(args: Sequence[str]) -> list[str]:
    """The arguments before `--ros-args` (ROS's own come after)."""
    args = list(args)
    return args[: args.index("--ros-args")] if "--ros-args" in args else args


def executor_of(args: Sequence[str]) -> str:
    """The executor `--executor NAME` asks for among the node's own arguments (default single)."""
    own = own_arguments(args)
    if "--executor" not in own:
        return "single"
    at = own.index("--executor")
    kind = own[at + 1] if at + 1 < len(own) else ""
    if kind not in EXECUTORS:
        raise InputError(f"--executor must be one of {', '.join(EXECUTORS)}, got {kind!r}")
    return kind


def run_node(make_node: Callable[..., Node], args: list[str] | None = None) -> int:
    """Spin the node `make_node()` builds until SIGINT or SIGTERM; 0 when it ended cleanly."""
    argv = sys.argv[1:] if args is None else args
    program = os.path.basename(sys.argv[0]) or make_node.__name__
    try:
        kind = executor_of(argv)
    except InputError as exc:
        print(f"{program}: error: {exc}", file=sys.stderr)
        return 2
    if wants_help(argv):
        module = sys.modules.get(make_node.__module__)
        print(node_help(make_node, program, (module.__doc__ if module else "") or ""))
        return 0
    raise_on_stop_signals()  # ours, not rclpy's: they land between callbacks (below)
    node = executor = None
    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
        try:
            node = make_node()
        except (InputError, InvalidParameterValueException, InvalidParameterTypeException) as exc:
            print(f"{program}: error: {exc}", file=sys.stderr)
            return 2
        executor = make_executor(kind)
        executor.add_node(node)
        while rclpy.ok():
            with deferred():  # a signal during a callback stops the spin once it returns
                executor.spin_once(timeout_sec=SIGNAL_LATENCY_S)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if executor is not None:
            executor.shutdown()
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
