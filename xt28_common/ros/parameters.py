"""Parameters of xt28's nodes: declared with descriptors, integers accepted for doubles.

A numeric parameter's descriptor comes from the `Range` its core declares (`descriptor_of`), the
range its validation checks, so the two cannot disagree.

rclpy types a parameter by its default, so `--ros-args -p rate_hz:=100` (an integer for a
double) would stop a node at start-up and `ros2 param set /node rate_hz 100` would be refused.
`declare` takes an integer override of a double as that double, and `accept_integers_for_doubles`
does the same for values set later; anything else of the wrong type is still refused by rclpy.
"""

from __future__ import annotations

from typing import Any

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.node import Node
from rclpy.parameter import Parameter

from xt28_common.ranges import Range


def descriptor_of(limits: Range) -> ParameterDescriptor:
    """The descriptor of a ranged number: its description and inclusive range."""
    if limits.integer:
        span = IntegerRange(from_value=int(limits.low), to_value=int(limits.high), step=1)
        return ParameterDescriptor(description=limits.doc, integer_range=[span])
    span = FloatingPointRange(from_value=float(limits.low), to_value=float(limits.high))
    return ParameterDescriptor(description=limits.doc, floating_point_range=[span])


def declare(node: Node, name: str, default: Any, description: Range | str) -> Any:
    """Declare a parameter described by a text or, for a number, by its range; an integer
    override of a double parameter counts as the double."""
    if isinstance(description, Range):
        description = descriptor_of(description)
    else:
        description = ParameterDescriptor(description=description)
    given = node._parameter_overrides.get(name)  # rclpy keeps the start-up overrides here
    if isinstance(default, float) and given is not None and given.type_ == Parameter.Type.INTEGER:
        node._parameter_overrides[name] = Parameter(name, Parameter.Type.DOUBLE, float(given.value))
    return node.declare_parameter(name, default, description).value


def accept_integers_for_doubles(node: Node) -> None:
    """Integers set later for a double parameter are taken as that double."""

    def convert(parameters: list[Parameter]) -> list[Parameter]:
        out = []
        for p in parameters:
            declared = node.has_parameter(p.name) and node.get_parameter(p.name).type_
            if p.type_ == Parameter.Type.INTEGER and declared == Parameter.Type.DOUBLE:
                p = Parameter(p.name, Parameter.Type.DOUBLE, float(p.value))
            out.append(p)
        return out

    node.add_pre_set_parameters_callback(convert)
