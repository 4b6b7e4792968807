"""What starts a controller node's update: its parameter `lockstep` by another name, for the
command lines that run it (`xt28 timing`, `xt28 run --mode realtime`)."""

from __future__ import annotations

TRIGGERS = {
    "sensors": "each sensor sample as it arrives (the node's lockstep mode: each sample answered "
    "at once)",
    "timer": "the node's own timer at the rate, free-running against the sensors",
}


def answers_each_sample(trigger: str) -> bool:
    """The controller node's `lockstep` for `trigger`."""
    if trigger not in TRIGGERS:
        raise ValueError(f"trigger must be one of {', '.join(TRIGGERS)}, got {trigger!r}")
    return trigger == "sensors"
