"""Controller regression: a fresh controller fed a run's recorded inputs must give its commands.

The bag of a controlled run holds what the controller read (chassis/imu and arms/joint_states of
the step before each control step), what it answered (cylinders/*_commands, logged at that
step's stamp, in corner order; contract 1's cylinders/*_command JointState too) and its set-up
(strategy, gains, suspension, machine parameters) in the custom data.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import numpy as np

from xt28_common import topics
from xt28_common.errors import BagError
from xt28_control.controller import SuspensionController
from xt28_control.gains import DEFAULT_GAINS
from xt28_sim.io.bag_reader import open_bag
from xt28_sim.io.messages import read_float64_array, read_imu, read_joint_state
from xt28_sim.model.controller_interface import ControllerContext
from xt28_sim.model.geometry import Geometry
from xt28_sim.model.params import load_params
from xt28_sim.model.signals import machine_readings
from xt28_sim.model.suspension_kinds import SUSPENSIONS


def check_controller(
    folder: str | Path,
    gains: dict | None = None,
    run: dict | None = None,
    warn: Callable[[str], None] = lambda text: None,
) -> dict:
    """Feed a bag's recorded controller inputs to a fresh controller and compare its commands.

    The controller, its gains, the suspension and the machine parameters come from the bag's
    custom data; what the bag does not record (a bag from `ros2 bag record` or converted by
    rosbags keeps none) comes from `run` (`controller`, `suspension`, `params_file`,
    `overrides`) or the defaults, each named through `warn`. `gains` tries other gains. Returns
    the commands compared and the largest relative difference (1e-9 or below: reproduced).
    """
    bag = open_bag(folder)
    for note in bag.notes:
        warn(note)
    custom, given = bag.custom_data, run or {}
    recorded_run = _json(custom, "run", folder)
    setup = {}
    for key, default in (("controller", None), ("suspension", None)):
        setup[key] = recorded_run.get(key) or given.get(key) or default
        if key not in recorded_run and setup[key] is not None:
            warn(f"the bag records no {key}: {setup[key]}, as given")
    suspension = SUSPENSIONS.get(setup["suspension"])
    if suspension is None or not suspension.commanded or setup["controller"] in (None, "none"):
        raise BagError(
            f"{folder}: no controller commands to check (controller {setup['controller']}, "
            f"suspension {setup['suspension']}): give --controller and --suspension"
        )
    recorded = _json(custom, "params", folder)
    if recorded:
        params = load_params().replace(**{k: v["value"] for k, v in recorded.items()})
    else:
        params = load_params(given.get("params_file") or None, given.get("overrides") or None)
        warn("the bag records no machine parameters: "
             + (given.get("params_file") or "the shipped xt28.yaml") + " and --set")  # fmt: skip
    recorded_gains = _json(custom, "controller_gains", folder)
    if not recorded_gains:
        warn("the bag records no controller gains: the defaults")
    geometry = Geometry(params)
    controller = SuspensionController(
        setup["controller"], DEFAULT_GAINS.replace(**(recorded_gains | (gains or {})))
    )
    period = params.numerics.physics_step_s * params.numerics.control_steps
    controller.reset(ControllerContext(suspension, period, params, geometry,
                                       geometry.static_state()))  # fmt: skip
    command = suspension.command_topic.name
    if bag.resolve(command) is None and bag.resolve(topics.CONTRACT_1_NAMES[command]):
        command = topics.CONTRACT_1_NAMES[command]  # a bag of contract 1
    wanted = (topics.CHASSIS_IMU.name, topics.ARM_STATES.name, command)
    names = {bag.resolve(t): t for t in wanted}
    if None in names:
        missing = [t for t in wanted if not bag.resolve(t)]
        raise BagError(f"{folder}: no {', '.join(missing)} to check the controller against")
    imu, arms, commands = {}, {}, {}
    for message in bag.messages(set(names)):
        kind = names[message.topic]
        if kind == topics.CHASSIS_IMU.name:
            imu[message.log_time_ns] = read_imu(message.data)
        elif kind == topics.ARM_STATES.name:
            arms[message.log_time_ns] = read_joint_state(message.data)
        elif message.type == topics.FLOAT64_ARRAY:
            commands[message.log_time_ns] = read_float64_array(message.data)[1]
        else:
            commands[message.log_time_ns] = read_joint_state(message.data).effort
    worst, compared = 0.0, 0
    for t_ns in sorted(set(imu) & set(arms)):
        i, a = imu[t_ns], arms[t_ns]
        readings = machine_readings(
            t_ns * 1e-9, i.linear_acceleration, i.angular_velocity, i.orientation_xyzw,
            a.position, a.velocity,
        )  # fmt: skip
        command = controller.step(readings).values
        if t_ns in commands:
            expected = np.array(commands[t_ns])
            scale = np.maximum(np.abs(expected), 1.0)
            worst = max(worst, float(np.max(np.abs(command - expected) / scale)))
            compared += 1
    if bag.damage:
        raise BagError(f"{folder}: {bag.damage} ({compared} commands compared before it)")
    return {"commands": compared, "max_relative_difference": worst, "reproduced": worst <= 1e-9}


def _json(custom: dict, key: str, folder) -> dict:
    """A JSON entry of the bag's custom data ({} when the bag has none)."""
    if key not in custom:
        return {}
    try:
        value = json.loads(custom[key])
    except (TypeError, json.JSONDecodeError) as exc:
        raise BagError(f"{folder}: the bag's custom data {key!r} is not JSON ({exc})") from None
    return value if isinstance(value, dict) else {}
