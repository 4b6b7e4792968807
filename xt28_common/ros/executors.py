"""rclpy's executors as xt28's nodes and launchers choose them by name: `single` (the
SingleThreadedExecutor) or `events` (the EventsExecutor, experimental in Jazzy: faster per
callback; `single` where this rclpy lacks it)."""

from __future__ import annotations

from rclpy.executors import SingleThreadedExecutor

EXECUTORS = ("single", "events")


def make_executor(kind: str, context=None):
    if kind not in EXECUTORS:
        raise ValueError(f"executor must be one of {', '.join(EXECUTORS)}, got {kind!r}")
    if kind == "events":
        try:
            from rclpy.experimental import EventsExecutor

            return EventsExecutor(context=context)
        except (ImportError, RuntimeError):
            pass
    return SingleThreadedExecutor(context=context)
