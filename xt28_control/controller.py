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

Estimator, law and realisation are compiled kernels: the in-process run and the controller node
call the same ones, so they compute the same commands to the bit.
"""

from __future__ import annotations

import numpy as np

from xt28_control.estimator import LEVER, OFFSET_X, CornerEstimator, readings_vector
from xt28_control.gains import DEFAULT_GAINS, ControlGains
from xt28_control.laws import STRATEGIES, allocation_matrix, gain_vector, law, term_flags
from xt28_metrics.errors import InputError
from xt28_sim.model.commands import COMMANDED, cylinder_capacity_n, safe_command
from xt28_sim.model.compiled import compiled
from xt28_sim.model.controller_interface import Command, ControllerContext
from xt28_sim.model.signals import SensorReadings


@compiled
def realise_semi_active(vertical, corners, arm_rate, limits, last):
    """Damping commands (into `last`, the previous ones) for vertical corner forces; limits:
    (c_min, c_max, largest change per period)."""
    c_min, c_max, step = limits[0], limits[1], limits[2]
    for i in range(6):
        force = vertical[i] / (corners[i, LEVER] / corners[i, OFFSET_X])
        cylinder_rate = corners[i, LEVER] * arm_rate[i]
        damping = c_min
        if force * cylinder_rate < 0.0:
            damping = min(max(-force / cylinder_rate, c_min), c_max)
        last[i] = min(max(damping, last[i] - step), last[i] + step)


@compiled
def realise_active(vertical, corners, arm_rate, limits, last):
    """Actuator force commands (into `last`, the previous ones) for vertical corner forces;
    limits: (pull capacity, push capacity, largest change per period)."""
    pull, push, step = limits[0], limits[1], limits[2]
    for i in range(6):
        force = vertical[i] / (corners[i, LEVER] / corners[i, OFFSET_X])
        force = min(max(force, last[i] - step), last[i] + step)
        last[i] = min(max(force, -pull), push)


REALISATIONS = {"semi_active": realise_semi_active, "active": realise_active}
"""How a suspension kind turns corner forces into its commands."""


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
        p, g = context.params, self.gains
        self.suspension = kind = context.suspension
        self.period = context.control_period_s
        self.estimator = CornerEstimator(context.geometry, context.static.arm_q_rad,
                                         self.period, g.highpass_hz)  # fmt: skip
        allocation = allocation_matrix(context.static.wheel_x_m, context.geometry.corner_y_m)
        self.share = np.ascontiguousarray(np.linalg.pinv(allocation))
        self._gains, self._terms = gain_vector(g), term_flags(self.strategy)
        self._vertical = np.zeros(6)
        safe = safe_command(kind, p.suspension, p.cylinder) if kind in COMMANDED else np.nan
        self._safe = np.full(6, safe)  # NaN: a passive element holds (takes no commands)
        self._realise = REALISATIONS.get(kind)
        if kind == "semi_active":
            s = p.suspension
            step = g.damping_rate_limit_n_s_per_m_per_s * self.period
            self._limits = np.array([s.damping_min_n_s_per_m, s.damping_max_n_s_per_m, step])
        else:
            push, pull = cylinder_capacity_n(p.cylinder)
            self._limits = np.array([pull, push, g.force_rate_limit_n_per_s * self.period])
        self._last = self._resting()

    def _resting(self) -> np.ndarray:
        """The last command before any: the safe damping, or no actuator force."""
        return self.safe_command() if self.suspension == "semi_active" else np.zeros(6)

    def safe_command(self) -> np.ndarray:
        return self._safe.copy()

    def step(self, readings: SensorReadings) -> Command:
        if self.strategy == "passive":
            return Command(np.full(6, np.nan))
        try:
            values = readings_vector(readings)
        except InputError:
            self._last = self._resting()
            return Command(self.safe_command(), safe=True)
        estimator = self.estimator
        estimator.advance(values)
        law(estimator.corners, estimator.chassis, self._gains, self._terms, self.share,
            self._vertical)  # fmt: skip
        self._realise(self._vertical, estimator.corners, values[6:12], self._limits, self._last)
        return Command(self._last.copy())
