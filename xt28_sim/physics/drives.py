"""The drive seam: what moves the machine forward, as torques on the wheel hubs and a force on the
sprung body.

A drive is given, each physics step, the step's state row (`plant_states`: the hub speeds
relative to the arms, as the motors' encoders see them, and the machine's forward speed) and
adds six hub torques and a force along world x on the sprung body's centre of mass to the
generalised forces (`kinematics.LOAD_SIZE`); its per-step work is compiled: a drive's arrays and
numbers are its `data`, a NamedTuple whose class it registers with its kernel in `KERNELS`, and
compiled code calls `drive_load(data, row, load)`. The plant applies the loads and knows no drive
by name; a run picks one from `DRIVES`.

- `constant_speed` (`SpeedHold`): the seed paper's condition, "a constant velocity and a straight
  travelling path". The forward speed is held at the set value, as a multibody tool's motion on
  the chassis would hold it, by a stiff critically damped PI force on the sprung body; the wheels
  roll free. The residual ripple is what a run reports as `speed_ripple_*`.
- `hub_pi`: the XT28's hydraulic hub motors, each a torque-limited PI loop on its wheel's speed.
  Wheels whose effective rolling radius changes over an obstacle fight each other through the
  ground, which drives the body fore and aft.
- `free_rolling`: no drive at all (the ride-mode rig: the body free fore and aft).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple, Protocol

import numpy as np

from xt28_sim.model.compiled import compiled, seam
from xt28_sim.model.params import MachineParams
from xt28_sim.physics.kinematics import BASE_FORCE, HUB_TORQUES
from xt28_sim.physics.plant_states import BASE_VELOCITY, WHEEL_SPEED

_FORWARD, _PUSH = BASE_VELOCITY.start, BASE_FORCE.start
_HUB, _HUB_TORQUE = WHEEL_SPEED.start, HUB_TORQUES.start


@dataclass(frozen=True)
class DriveSetting:
    """What a drive is set to: the run's speed and what it means at each hub."""

    speed_m_s: float
    wheel_speed_rad_s: list[float]
    """Each hub's speed at the set forward speed (about its static rolling radius)."""
    machine_mass_kg: float
    dt_s: float


def drive_load(data, row, load):
    """Compiled code only: add this step's hub torques (N m) and push on the sprung body (N) to
    load, by the drive whose data this is."""


KERNELS = seam(drive_load, "drive")


class Drive(Protocol):
    data: NamedTuple
    """Its arrays and numbers (registered in KERNELS)."""

    def apply(self, row: np.ndarray, load: np.ndarray) -> None:
        """`drive_load` from Python."""
        ...


class _Drive:
    name: str
    """Its choice's name (`DRIVES`)."""
    data: NamedTuple

    def apply(self, row: np.ndarray, load: np.ndarray) -> None:
        KERNELS[type(self.data)](self.data, row, load)


class SpeedHoldData(NamedTuple):
    gains: np.ndarray
    """Proportional gain (N s/m), integral gain (N/m), set speed (m/s), step (s)."""
    integral: np.ndarray
    """The speed error's integral (m), one value."""


class SpeedHold(_Drive):
    """The forward speed held by a force on the sprung body, the wheels rolling free: PI, tuned
    critically damped on the machine's mass with `drive.speed_hold_time_constant_s`."""

    name = "constant_speed"

    def __init__(self, params: MachineParams, setting: DriveSetting) -> None:
        tau, mass = params.drive.speed_hold_time_constant_s, setting.machine_mass_kg
        gains = np.array([mass / tau, mass / (4.0 * tau * tau), setting.speed_m_s, setting.dt_s])
        self.data = SpeedHoldData(gains, np.zeros(1))


@compiled
def speed_hold(d, row, load):
    gains, integral = d.gains, d.integral
    error = gains[2] - row[_FORWARD]
    integral[0] += error * gains[3]
    load[_PUSH] += gains[0] * error + gains[1] * integral[0]


KERNELS[SpeedHoldData] = speed_hold


class HubLoopsData(NamedTuple):
    target: np.ndarray
    """Each hub's set speed (rad/s)."""
    gains: np.ndarray
    """Proportional gain (N m s/rad), integral gain (N m/rad), torque limit (N m), step (s)."""
    integral: np.ndarray
    """Each loop's speed error integral (rad)."""


class HubSpeedLoops(_Drive):
    """Torque-limited PI loops holding each wheel at its set speed (no wind-up while saturated)."""

    name = "hub_pi"

    def __init__(self, params: MachineParams, setting: DriveSetting) -> None:
        hub = params.hub_motor
        gains = np.array([hub.speed_gain_nm_s_per_rad, hub.integral_gain_nm_per_rad,
                          hub.torque_max_nm, setting.dt_s])  # fmt: skip
        target = np.asarray(setting.wheel_speed_rad_s, dtype=float)
        self.data = HubLoopsData(target, gains, np.zeros(6))


@compiled
def hub_speed_loops(d, row, load):
    target, integral = d.target, d.integral
    kp, ki, limit, dt = d.gains[0], d.gains[1], d.gains[2], d.gains[3]
    for i in range(6):
        error = target[i] - row[_HUB + i]
        raw = kp * error + ki * integral[i]
        if -limit <= raw <= limit:
            integral[i] += error * dt
            load[_HUB_TORQUE + i] += raw
        else:
            load[_HUB_TORQUE + i] += limit if raw > 0.0 else -limit


KERNELS[HubLoopsData] = hub_speed_loops


class NoDrive(NamedTuple):
    """Free rolling's data: none."""


class FreeRolling(_Drive):
    """No drive: the wheels roll free and nothing holds the speed."""

    name = "free_rolling"

    def __init__(self, params: MachineParams, setting: DriveSetting) -> None:
        self.data = NoDrive()


@compiled
def free_rolling(d, row, load):
    pass


KERNELS[NoDrive] = free_rolling


DriveModel = Callable[[MachineParams, DriveSetting], Drive]
"""A drive class: built by the plant for its run's setting."""

DRIVES: dict[str, DriveModel] = {d.name: d for d in (SpeedHold, HubSpeedLoops, FreeRolling)}
"""The drives by name (a run's options resolve the name here, once; the plant gets the class)."""
DEFAULT_DRIVE = SpeedHold.name
