"""The topic contract (`xt28_common.topics`) in rclpy's terms: QoS profiles, message classes,
and publishers and subscriptions made from a contract topic, so that no node repeats a name, a
type or a QoS."""

from __future__ import annotations

import importlib
from collections.abc import Callable

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from xt28_common.errors import BagError
from xt28_common.topics import Qos, Topic


def message_class(type_name: str):
    """The rclpy message class of `pkg/msg/Type`."""
    package, kind, name = type_name.split("/")
    try:
        return getattr(importlib.import_module(f"{package}.{kind}"), name)
    except (ImportError, AttributeError):
        raise BagError(
            f"unknown message type {type_name!r}: its package is not installed"
        ) from None


def qos_profile(qos: Qos) -> QoSProfile:
    """rclpy's QoS profile of a declared (or recorded) one."""
    return QoSProfile(
        depth=qos.depth,
        history=HistoryPolicy.KEEP_ALL if qos.history == "keep_all" else HistoryPolicy.KEEP_LAST,
        reliability=ReliabilityPolicy.BEST_EFFORT
        if qos.reliability == "best_effort"
        else ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL
        if qos.durability == "transient_local"
        else DurabilityPolicy.VOLATILE,
    )


def publisher(node: Node, topic: Topic):
    """A publisher on `topic` with its type and QoS (it takes messages or their CDR bytes)."""
    return node.create_publisher(message_class(topic.type), topic.name, qos_profile(topic.qos))


def lifecycle_publisher(node, topic: Topic):
    """A lifecycle node's publisher on `topic`: it sends only while the node is active."""
    return node.create_lifecycle_publisher(
        message_class(topic.type), topic.name, qos_profile(topic.qos)
    )


def subscription(
    node: Node, topic: Topic, callback: Callable, raw: bool = False, depth: int | None = None
):
    """A subscription to `topic` with its type and QoS; `raw` hands the callback the serialised
    bytes, `depth` gives a queue deeper than the contract's (a subscriber that must not drop)."""
    qos = qos_profile(topic.qos)
    if depth is not None:
        qos.depth = depth
    return node.create_subscription(message_class(topic.type), topic.name, callback, qos, raw=raw)
