"""Replay a recorded run: publish its bag's topics, serialised as recorded, for any node.

Each topic gets a publisher of its recorded type with its recorded QoS; messages go out as raw
CDR in log-time order, paced by their log times divided by `rate` (which, as for `ros2 bag
play`, must be positive: a fast replay is a large rate, and a subscriber needs a queue deep
enough for it). The bag's own /clock messages drive nodes running on sim time. Topics of types
this machine has no message package for are left out, with a warning naming them; a bag damaged
part way is replayed up to the damage, which is then reported.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import rclpy
from rclpy.node import Node

from xt28_common.errors import BagError
from xt28_common.ros.contract import message_class, qos_profile
from xt28_sim.io.bag_reader import check_rate, open_bag, paced


def replay(node: Node, bag: str | Path, rate: float = 1.0,
           warn: Callable[[str], None] = print) -> int:  # fmt: skip
    """Publish every message of `bag` from `node`; returns how many went out."""
    check_rate(rate)
    opened = open_bag(bag)
    for note in opened.notes:
        warn(f"{opened.path}: {note}")
    publishers, skipped = {}, []
    for name, topic in opened.topics.items():
        try:
            kind = message_class(topic.type)
        except BagError:
            skipped.append(f"{name} ({topic.type})")
            continue
        publishers[name] = node.create_publisher(kind, name, qos_profile(topic.qos))
    if skipped:
        warn(f"{opened.path}: not replayed, no message package for: {', '.join(skipped)}")
    count = 0
    for message in paced(opened.messages(set(publishers)), rate):
        publishers[message.topic].publish(message.data)
        count += 1
    if opened.damage:
        raise BagError(f"{opened.file}: {opened.damage}; {count} messages were replayed")
    return count


def replay_bag(bag: str | Path, rate: float = 1.0, warn: Callable[[str], None] = print) -> int:
    """Replay from a node of its own (init, publish everything, shut down)."""
    check_rate(rate)
    rclpy.init()
    node = rclpy.create_node("xt28_replay")
    try:
        return replay(node, bag, rate, warn)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
