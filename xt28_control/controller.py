"""The suspension controller: estimator, law and realisation behind the simulator's seam.

Realisations of a desired vertical corner force f (pushing body up, wheel down):
- the cylinder force that gives it is F = f / t, with t = dL/dq / x_w the arm's transmission
  (tyre-load change per unit cylinder force) at the measured arm angle;
- `semi_active`: the damper can only resist the cylinder's motion: where F and the cylinder rate
  dL/dt have opposite signs the command is c = -F / (dL/dt), clipped to [c_min, c_max]; elsewhere
  c_min. So the command never asks for energy (F dL/dt <= 0 for the damper, always);
  The damping command is also rate-limited (`damping_rate_limit_n_s_per_m_per_s`);
- `active`: F itself, clamped to the cylinder's capacity and to the force rate limit per period.
Inputs that cannot be used (NaN, inf, wrong sizes) give the safe command: semi-active a fixed mid
damping, active zero actuator force.
"""

from __future__ import annotations

import numpy as np

from xt28_control.estimator import CornerEstimator
from xt28_control.gains import DEFAULT_GAINS, ControlGains
from xt28_control.laws import STRATEGIES, allocation_matrix, corner_forces
from xt28_metrics.errors import InputError
from xt28_sim.model.commands import COMMANDED, cylinder_capacity_n, safe_command
from xt28_sim.model.controller_interface import Command, ControllerContext
from xt28_sim.model.signals import SensorReadings


class SuspensionController:
    """A strategy realised for the run's suspension (semi_active or active)."""

    def __init__(self, strategy: str, gains: ControlGains = DEFAULT_GAINS) -> None:
        if strategy not in STRATEGIES:
            raise InputError(f"unknown strategy {strategy!r} ({', '.join(STRATEGIES)})")
        self.strategy = strategy
        self.gains = gains.validated()

    def reset(self, context: ControllerContext) -> None:
        if self.strategy != "passive" and context.suspension not in COMMANDED:
            raise InputError(
                f"strategy {self.strategy} needs a semi_active or active suspension, "
                f"not {context.suspension}"
            )
        p = context.params
        self.suspension = context.suspension
        self.period = context.control_period_s
        self.estimator = CornerEstimator(context.geometry, context.static.arm_q_rad,
                                         self.period, self.gains.highpass_hz)  # fmt: skip
        allocation = allocation_matrix(context.static.wheel_x_m, context.geometry.corner_y_m)
        self.share = np.linalg.pinv(allocation)
        self.c_min = p.suspension.damping_min_n_s_per_m
        self.c_max = p.suspension.damping_max_n_s_per_m
        self.push, self.pull = cylinder_capacity_n(p.cylinder)
        kind = self.suspension
        safe = safe_command(kind, p.suspension, p.cylinder) if kind in COMMANDED else np.nan
        self._safe = np.full(6, safe)  # NaN: a passive element holds (takes no commands)
        self.last_force = np.zeros(6)
        self.last_damping = self.safe_command() if kind == "semi_active" else np.zeros(6)

    def safe_command(self) -> np.ndarray:
        return self._safe.copy()

    def step(self, readings: SensorReadings) -> Command:
        if self.strategy == "passive":
            return Command(np.full(6, np.nan))
        try:
            states = self.estimator.update(readings)
        except InputError:
            self.last_force = np.zeros(6)
            self.last_damping = self.safe_command()
            return Command(self.safe_command(), safe=True)
        vertical = corner_forces(self.strategy, self.gains, states, self.share)
        transmission = states.lever_m / states.wheel_offset_x_m
        force = vertical / transmission
        if self.suspension == "semi_active":
            damping = self._damping(force, states.lever_m * np.asarray(readings.arm_rate_rad_s))
            step = self.gains.damping_rate_limit_n_s_per_m_per_s * self.period
            self.last_damping = np.clip(damping, self.last_damping - step, self.last_damping + step)
            return Command(self.last_damping)
        step = self.gains.force_rate_limit_n_per_s * self.period
        force = np.clip(force, self.last_force - step, self.last_force + step)
        self.last_force = np.clip(force, -self.pull, self.push)
        return Command(self.last_force)

    def _damping(self, force: np.ndarray, cylinder_rate: np.ndarray) -> np.ndarray:
        dissipative = force * cylinder_rate < 0.0
        wanted = -force / np.where(dissipative, cylinder_rate, 1.0)
        return np.where(dissipative, np.clip(wanted, self.c_min, self.c_max), self.c_min)
