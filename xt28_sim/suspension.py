"""Suspension elements in the six pendulum-arm cylinders: unsuspended, passive, semi-active, active.

Each element turns cylinder length L, rate dL/dt and the controller's command into the force it
really applies along the cylinder (push > 0, which lowers the wheel), keeping whatever internal
state its hardware has. Springs are preloaded so that the machine stands at its static ride
height: F_spring = F0 + k (L0 - L), with L0, F0 of the static state.

- `unsuspended`: no element; the arm joint is fixed at its static angle (the plant's job).
- `passive`: spring plus linear damper -c dL/dt. Command ignored.
- `semi_active`: spring plus a variable damper whose coefficient follows the commanded one
  (clipped to [c_min, c_max]) with a first-order lag. c >= 0, so the damper never adds energy.
  Command: damping coefficient, N s/m (NaN keeps the last command).
- `active`: actuator force following the command with a first-order lag and a rate limit, in
  parallel with a spring (whose preload carries the static load) and a damper; the total stays
  within the cylinder's push and pull capacity. Command: actuator force, N (NaN keeps the last).
"""

from __future__ import annotations

import math

import numpy as np

from xt28_metrics.errors import InputError
from xt28_sim.params import CylinderParams, SuspensionParams

KINDS = ("unsuspended", "passive", "semi_active", "active")


def cylinder_capacity_n(cylinder: CylinderParams) -> tuple[float, float]:
    """Largest push and pull force of the cylinder at its maximum pressure."""
    bore = math.pi / 4.0 * cylinder.bore_m**2
    annulus = bore - math.pi / 4.0 * cylinder.rod_m**2
    return cylinder.pressure_max_pa * bore, cylinder.pressure_max_pa * annulus


class SuspensionElement:
    """Base: the preloaded spring shared by every suspended element."""

    kind = "passive"

    def __init__(
        self,
        params: SuspensionParams,
        static_length_m: np.ndarray,
        static_force_n: np.ndarray,
        stiffness_n_per_m: float,
        dt_s: float,
    ) -> None:
        self.p = params
        self.l0 = np.asarray(static_length_m, dtype=float)
        self.f0 = np.asarray(static_force_n, dtype=float)
        self.k = stiffness_n_per_m
        self.dt = dt_s
        self.damper_force_n = np.zeros(6)
        """Force of the dissipative part in the last step (for energy checks)."""

    def spring(self, length_m: np.ndarray) -> np.ndarray:
        return self.f0 + self.k * (self.l0 - length_m)

    def force(self, length_m: np.ndarray, rate_m_s: np.ndarray, command: np.ndarray) -> np.ndarray:
        """Applied cylinder force for this physics step."""
        raise NotImplementedError


class Passive(SuspensionElement):
    kind = "passive"

    def __init__(self, params, static_length_m, static_force_n, dt_s) -> None:
        super().__init__(
            params, static_length_m, static_force_n, params.spring_stiffness_n_per_m, dt_s
        )

    def force(self, length_m, rate_m_s, command):
        self.damper_force_n = -self.p.damping_n_s_per_m * rate_m_s
        return self.spring(length_m) + self.damper_force_n


class SemiActive(SuspensionElement):
    kind = "semi_active"

    def __init__(self, params, static_length_m, static_force_n, dt_s) -> None:
        super().__init__(
            params, static_length_m, static_force_n, params.spring_stiffness_n_per_m, dt_s
        )
        c0 = min(
            max(params.damping_n_s_per_m, params.damping_min_n_s_per_m),
            params.damping_max_n_s_per_m,
        )
        self.damping = np.full(6, c0)
        self._command = self.damping.copy()
        self._blend = 1.0 - math.exp(-dt_s / params.damper_time_constant_s)

    def force(self, length_m, rate_m_s, command):
        command = np.asarray(command, dtype=float)
        self._command = np.where(np.isnan(command), self._command, command)
        target = np.clip(self._command, self.p.damping_min_n_s_per_m, self.p.damping_max_n_s_per_m)
        self.damping += (target - self.damping) * self._blend
        self.damper_force_n = -self.damping * rate_m_s
        return self.spring(length_m) + self.damper_force_n


class Active(SuspensionElement):
    kind = "active"

    def __init__(self, params, static_length_m, static_force_n, dt_s, capacity_n) -> None:
        super().__init__(
            params, static_length_m, static_force_n, params.active_spring_stiffness_n_per_m, dt_s
        )
        self.actuator_n = np.zeros(6)
        self._command = np.zeros(6)
        self._blend = 1.0 - math.exp(-dt_s / params.actuator_time_constant_s)
        self._max_change = params.actuator_rate_limit_n_per_s * dt_s
        self.push_n, self.pull_n = capacity_n

    def force(self, length_m, rate_m_s, command):
        command = np.asarray(command, dtype=float)
        self._command = np.where(np.isnan(command), self._command, command)
        change = np.clip(
            (self._command - self.actuator_n) * self._blend, -self._max_change, self._max_change
        )
        self.actuator_n = np.clip(self.actuator_n + change, -self.pull_n, self.push_n)  # no wind-up
        self.damper_force_n = -self.p.active_damping_n_s_per_m * rate_m_s
        total = self.spring(length_m) + self.damper_force_n + self.actuator_n
        return np.clip(total, -self.pull_n, self.push_n)


def make_element(
    kind: str,
    params: SuspensionParams,
    cylinder: CylinderParams,
    static_length_m: np.ndarray,
    static_force_n: np.ndarray,
    dt_s: float,
) -> SuspensionElement | None:
    """The element of `kind` (None for unsuspended, whose arms are fixed)."""
    if kind == "unsuspended":
        return None
    if kind == "passive":
        return Passive(params, static_length_m, static_force_n, dt_s)
    if kind == "semi_active":
        if params.damping_min_n_s_per_m > params.damping_max_n_s_per_m:
            raise InputError("suspension.damping_min_n_s_per_m exceeds damping_max_n_s_per_m")
        return SemiActive(params, static_length_m, static_force_n, dt_s)
    if kind == "active":
        return Active(params, static_length_m, static_force_n, dt_s, cylinder_capacity_n(cylinder))
    raise InputError(f"unknown suspension {kind!r} ({', '.join(KINDS)})")
