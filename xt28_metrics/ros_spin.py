"""The `main()` of every xt28 node: `--help`, init, spin until SIGINT or SIGTERM, shut down cleanly.

SIGINT and SIGTERM are rclpy's to handle: they shut the context down, which ends the spin
(ExternalShutdownException, or an RCLError from a callback the shutdown caught half way); the
node is then destroyed, which closes whatever it writes, and the process exits 0 without a
traceback. `--help` (or `-h`) before any `--ros-args` prints the
node's usage, its module's description (topics, services) and its parameters with their
defaults and descriptions, read from a node built with discovery off, and exits.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Sequence

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

HELP_FLAGS = ("-h", "--help")


def wants_help(args: Sequence[str]) -> bool:
    """`--help` among the arguments before `--ros-args` (ROS's own arguments come after)."""
    before = list(args)[: list(args).index("--ros-args")] if "--ros-args" in args else list(args)
    return any(a in HELP_FLAGS for a in before)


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
        f"usage: {program} [-h] [--ros-args -p NAME:=VALUE ... --params-file FILE "
        f"-r __ns:=/NAMESPACE]"
    )
    return "\n".join([usage, "", description.strip(), "", f"node {fqn}; parameters:", *rows, ""])


def run_node(make_node: Callable[..., Node], args: list[str] | None = None) -> int:
    """Spin the node `make_node()` builds until SIGINT or SIGTERM; 0 when it ended cleanly."""
    argv = sys.argv[1:] if args is None else args
    if wants_help(argv):
        module = sys.modules.get(make_node.__module__)
        program = os.path.basename(sys.argv[0]) or make_node.__name__
        print(node_help(make_node, program, (module.__doc__ if module else "") or ""))
        return 0
    rclpy.init(args=args)
    node = None
    try:
        node = make_node()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok():  # a failure of the node's own; else the shutdown caught a callback
            raise  # half way (a publish or a wait on the context just shut down)
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
