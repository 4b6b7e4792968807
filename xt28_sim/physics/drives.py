"""The drive seam: what moves the machine forward, as torques on the wheel hubs and a force on the
sprung body.

A drive is given, each physics step, the step's state row (`plant_states`: the hub speeds
relative to the arms, as the motors' encoders see them, and the machine's forward speed) and
adds six hub torques and a force along world x on the sprung body's centre of mass to the
generalised forces (`kinematics.LOAD_SIZE`); its per-step work is compiled. The plant applies them
and knows no drive by name; a run picks one from `DRIVES`.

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
from typing import Protocol

import numpy as np

from xt28_sim.model.compiled import compiled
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


class Drive(Protocol):
    def apply(self, row: np.ndarray, load: np.ndarray) -> None:
        """Add this step's hub torques (N m) and push on the sprung body (N) to load."""
        ...


class SpeedHold:
    """The forward speed held by a force on the sprung body, the wheels rolling free: PI, tuned
    critically damped on the machine's mass with `drive.speed_hold_time_constant_s`."""

    def __init__(self, params: MachineParams, setting: DriveSetting) -> None:
        tau, mass = params.drive.speed_hold_time_constant_s, setting.machine_mass_kg
        self.gains = np.array([mass / tau, mass / (4.0 * tau * tau), setting.speed_m_s,
                               setting.dt_s])  # fmt: skip
        """Proportional gain (N s/m), integral gain (N/m), set speed (m/s), step (s)."""
        self.integral = np.zeros(1)

    def apply(self, row, load):
        speed_hold(row, self.gains, self.integral, load)


@compiled
def speed_hold(row, gains, integral, load):
    error = gains[2] - row[_FORWARD]
    integral[0] += error * gains[3]
    load[_PUSH] += gains[0] * error + gains[1] * integral[0]


class HubSpeedLoops:
    """Torque-limited PI loops holding each wheel at its set speed (no wind-up while saturated)."""

    def __init__(self, params: MachineParams, setting: DriveSetting) -> None:
        hub = params.hub_motor
        self.target = np.asarray(setting.wheel_speed_rad_s, dtype=float)
        self.gains = np.array([hub.speed_gain_nm_s_per_rad, hub.integral_gain_nm_per_rad,
                               hub.torque_max_nm, setting.dt_s])  # fmt: skip
        """Proportional gain (N m s/rad), integral gain (N m/rad), torque limit (N m), step (s)."""
        self.integral = np.zeros(6)

    def apply(self, row, load):
        hub_speed_loops(row, self.target, self.gains, self.integral, load)


@compiled
def hub_speed_loops(row, target, gains, integral, load):
    kp, ki, limit, dt = gains[0], gains[1], gains[2], gains[3]
    for i in range(6):
        error = target[i] - row[_HUB + i]
        raw = kp * error + ki * integral[i]
        if -limit <= raw <= limit:
            integral[i] += error * dt
            load[_HUB_TORQUE + i] += raw
        else:
            load[_HUB_TORQUE + i] += limit if raw > 0.0 else -limit


class FreeRolling:
    """No drive: the wheels roll free and nothing holds the speed."""

    def __init__(self, params: MachineParams, setting: DriveSetting) -> None:
        pass

    def apply(self, row, load):
        pass


DRIVES: dict[str, Callable[[MachineParams, DriveSetting], Drive]] = {
    "constant_speed": SpeedHold,
    "hub_pi": HubSpeedLoops,
    "free_rolling": FreeRolling,
}
"""The drives by name (runs, the command line and the simulator node take their choices here)."""
DEFAULT_DRIVE = "constant_speed"
