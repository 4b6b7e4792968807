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
from collections.abc import Sequence

from xt28_metrics.errors import InputError
from xt28_sim.model.commands import KINDS, cylinder_capacity_n
from xt28_sim.model.params import CylinderParams, SuspensionParams


def _clip(value: float, low: float, high: float) -> float:
    return low if value < low else (high if value > high else value)


class SuspensionElement:
    """Base: the preloaded spring shared by every suspended element. Values per corner (6)."""

    kind = "passive"

    def __init__(
        self,
        params: SuspensionParams,
        static_length_m: Sequence[float],
        static_force_n: Sequence[float],
        stiffness_n_per_m: float,
        dt_s: float,
    ) -> None:
        self.p = params
        self.l0 = [float(v) for v in static_length_m]
        self.f0 = [float(v) for v in static_force_n]
        self.k = stiffness_n_per_m
        self.dt = dt_s
        self.damper_force_n = [0.0] * 6
        """Force of the dissipative part in the last step (for energy checks)."""
        self.saturated_steps = 0
        """Corner-steps at the cylinder's push or pull capacity (an actuator limit)."""

    def springs(self, length_m: Sequence[float]) -> list[float]:
        k = self.k
        return [f0 + k * (l0 - x) for f0, l0, x in zip(self.f0, self.l0, length_m, strict=True)]

    def force(
        self, length_m: Sequence[float], rate_m_s: Sequence[float], command: Sequence[float]
    ) -> list[float]:
        """Applied cylinder force of each corner for this physics step."""
        raise NotImplementedError

    @staticmethod
    def _held(previous: list[float], command: Sequence[float]) -> list[float]:
        """The new command where one is given, the previous where it is NaN."""
        return [p if math.isnan(c) else float(c) for p, c in zip(previous, command, strict=True)]


class Passive(SuspensionElement):
    kind = "passive"

    def __init__(self, params, static_length_m, static_force_n, dt_s) -> None:
        super().__init__(
            params, static_length_m, static_force_n, params.spring_stiffness_n_per_m, dt_s
        )

    def force(self, length_m, rate_m_s, command):
        c = self.p.damping_n_s_per_m
        self.damper_force_n = [-c * v for v in rate_m_s]
        return [f + d for f, d in zip(self.springs(length_m), self.damper_force_n, strict=True)]


class SemiActive(SuspensionElement):
    kind = "semi_active"

    def __init__(self, params, static_length_m, static_force_n, dt_s) -> None:
        super().__init__(
            params, static_length_m, static_force_n, params.spring_stiffness_n_per_m, dt_s
        )
        c0 = _clip(params.damping_n_s_per_m, params.damping_min_n_s_per_m,
                   params.damping_max_n_s_per_m)  # fmt: skip
        self.damping = [c0] * 6
        self._command = [c0] * 6
        self._blend = 1.0 - math.exp(-dt_s / params.damper_time_constant_s)

    def force(self, length_m, rate_m_s, command):
        self._command = self._held(self._command, command)
        low, high, blend = self.p.damping_min_n_s_per_m, self.p.damping_max_n_s_per_m, self._blend
        self.damping = [
            c + (_clip(target, low, high) - c) * blend
            for c, target in zip(self.damping, self._command, strict=True)
        ]
        self.damper_force_n = [-c * v for c, v in zip(self.damping, rate_m_s, strict=True)]
        return [f + d for f, d in zip(self.springs(length_m), self.damper_force_n, strict=True)]


class Active(SuspensionElement):
    kind = "active"

    def __init__(self, params, static_length_m, static_force_n, dt_s, capacity_n) -> None:
        super().__init__(
            params, static_length_m, static_force_n, params.active_spring_stiffness_n_per_m, dt_s
        )
        self.actuator_n = [0.0] * 6
        self._command = [0.0] * 6
        self._blend = 1.0 - math.exp(-dt_s / params.actuator_time_constant_s)
        self._max_change = params.actuator_rate_limit_n_per_s * dt_s
        self.push_n, self.pull_n = capacity_n

    def force(self, length_m, rate_m_s, command):
        self._command = self._held(self._command, command)
        step, push, pull = self._max_change, self.push_n, self.pull_n
        self.actuator_n = [  # first-order lag, rate limit, and no wind-up past the capacity
            _clip(a + _clip((c - a) * self._blend, -step, step), -pull, push)
            for a, c in zip(self.actuator_n, self._command, strict=True)
        ]
        c = self.p.active_damping_n_s_per_m
        self.damper_force_n = [-c * v for v in rate_m_s]
        parts = zip(self.springs(length_m), self.damper_force_n, self.actuator_n, strict=True)
        applied = [_clip(f + d + a, -pull, push) for f, d, a in parts]
        self.saturated_steps += applied.count(push) + applied.count(-pull)
        return applied


def make_element(
    kind: str,
    params: SuspensionParams,
    cylinder: CylinderParams,
    static_length_m: Sequence[float],
    static_force_n: Sequence[float],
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
