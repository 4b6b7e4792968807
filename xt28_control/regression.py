"""Controller regression: a fresh controller fed a run's recorded inputs must give its commands.

The bag of a controlled run holds what the controller read (chassis/imu and arms/joint_states of
the step before each control step), what it answered (cylinders/*_command, stamped with that
step) and its set-up (strategy, gains, suspension, machine parameters) in the custom data.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from xt28_control.controller import SuspensionController
from xt28_control.gains import ControlGains
from xt28_sim import cdr
from xt28_sim.controller import ControllerContext
from xt28_sim.geometry import Geometry
from xt28_sim.params import load_params
from xt28_sim.rosbag import BagError, read_messages, read_metadata
from xt28_sim.run_bag import COMMAND_TOPICS
from xt28_sim.sensors import SensorReadings


def check_controller(folder: str | Path, gains: dict | None = None) -> dict:
    """Feed a bag's recorded controller inputs to a fresh controller and compare its commands.

    The controller, its gains, the suspension and the machine parameters come from the bag's
    custom data (or `gains` to try others). Returns the commands compared and the largest
    relative difference (1e-9 or below: the controller reproduces the run).
    """
    custom = read_metadata(folder).get("custom_data", {})
    try:
        run = json.loads(custom["run"])
        recorded = json.loads(custom["params"])
        recorded_gains = json.loads(custom.get("controller_gains", "{}"))
    except (KeyError, json.JSONDecodeError) as exc:
        raise BagError(f"{folder}: no run set-up in the bag's custom data ({exc})") from None
    topic = COMMAND_TOPICS.get(run.get("suspension"))
    if topic is None or run.get("controller") in (None, "none"):
        raise BagError(f"{folder}: the run had no controller commands to check")
    params = load_params().replace(**{k: v["value"] for k, v in recorded.items()})
    geometry = Geometry(params)
    controller = SuspensionController(
        run["controller"], ControlGains(**(recorded_gains | (gains or {}))).validated()
    )
    period = params.numerics.physics_step_s * params.numerics.control_steps
    controller.reset(ControllerContext(run["suspension"], period, params, geometry,
                                       geometry.static_state()))  # fmt: skip
    imu, arms, commands = {}, {}, {}
    for message in read_messages(folder, {"chassis/imu", "arms/joint_states", topic}):
        if message.topic == "chassis/imu":
            imu[message.log_time_ns] = cdr.read_imu(message.data)
        elif message.topic == "arms/joint_states":
            arms[message.log_time_ns] = cdr.read_joint_state(message.data)
        else:
            commands[message.log_time_ns] = cdr.read_joint_state(message.data).effort
    nan3, nan4, nan6 = np.full(3, np.nan), np.full(4, np.nan), np.full(6, np.nan)
    worst, compared = 0.0, 0
    for t_ns in sorted(imu):
        i, a = imu[t_ns], arms[t_ns]
        readings = SensorReadings(
            t_ns * 1e-9, nan3, nan3, nan4, np.array(i.linear_acceleration),
            np.array(i.angular_velocity), np.array(i.orientation_xyzw), np.array(a.position),
            np.array(a.velocity), np.array(a.effort), nan6,
        )  # fmt: skip
        command = controller.step(readings)
        if t_ns in commands:
            expected = np.array(commands[t_ns])
            scale = np.maximum(np.abs(expected), 1.0)
            worst = max(worst, float(np.max(np.abs(command - expected) / scale)))
            compared += 1
    return {"commands": compared, "max_relative_difference": worst, "reproduced": worst <= 1e-9}
