"""The `main()` of every xt28 node: init, spin until interrupted, shut down cleanly."""

from __future__ import annotations

from collections.abc import Callable

import rclpy
from rclpy.node import Node


def run_node(make_node: Callable[[], Node], args: list[str] | None = None) -> int:
    rclpy.init(args=args)
    node = make_node()
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
