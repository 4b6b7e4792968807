"""Replay a recorded run: publish its bag's topics, serialised as recorded, for any node.

Each topic gets a publisher of its recorded type with its recorded QoS; messages go out as raw
CDR in log-time order, paced by their log times divided by `rate` (`rate` <= 0: as fast as
possible). The bag's own /clock messages drive nodes running on sim time.
"""

from __future__ import annotations

import importlib
import time
from pathlib import Path

import rclpy
import yaml
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from xt28_sim.rosbag import BagError, read_messages, read_metadata


def message_class(type_name: str):
    package, kind, name = type_name.split("/")
    try:
        return getattr(importlib.import_module(f"{package}.{kind}"), name)
    except (ImportError, AttributeError):
        raise BagError(
            f"unknown message type {type_name!r}: its package is not installed"
        ) from None


def qos_of(offered: str) -> QoSProfile:
    """The QoS a topic was recorded with (rosbag2's offered_qos_profiles YAML)."""
    profiles = yaml.safe_load(offered) or [{}]
    p = profiles[0]
    return QoSProfile(
        depth=int(p.get("depth", 10)),
        history=HistoryPolicy.KEEP_ALL if p.get("history") == 2 else HistoryPolicy.KEEP_LAST,
        reliability=ReliabilityPolicy.BEST_EFFORT
        if p.get("reliability") == 2
        else ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL
        if p.get("durability") == 1
        else DurabilityPolicy.VOLATILE,
    )


def replay(node: Node, bag: str | Path, rate: float = 1.0) -> int:
    """Publish every message of `bag` from `node`; returns how many went out."""
    topics = read_metadata(bag)["topics_with_message_count"]
    publishers = {
        t["topic_metadata"]["name"]: node.create_publisher(
            message_class(t["topic_metadata"]["type"]),
            t["topic_metadata"]["name"],
            qos_of(t["topic_metadata"]["offered_qos_profiles"]),
        )
        for t in topics
    }
    start_wall, start_log, count = time.monotonic(), None, 0
    for message in read_messages(bag):
        if start_log is None:
            start_log = message.log_time_ns
        if rate > 0:
            due = start_wall + (message.log_time_ns - start_log) * 1e-9 / rate
            delay = due - time.monotonic()
            if delay > 0:
                time.sleep(delay)
        publishers[message.topic].publish(message.data)
        count += 1
    return count


def replay_bag(bag: str | Path, rate: float = 1.0) -> int:
    """Replay from a node of its own (init, publish everything, shut down)."""
    rclpy.init()
    node = rclpy.create_node("xt28_replay")
    try:
        return replay(node, bag, rate)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
