"""What a suspension command means and what it may ask for, per kind of suspension.

`semi_active` takes a damping coefficient (N s/m), `active` an actuator force (N, push > 0,
which lowers the wheel); `unsuspended` and `passive` take none. The safe command is what the
machine falls back to when its controller fails.
"""

from __future__ import annotations

import math

from xt28_common.errors import InputError
from xt28_sim.model.params import CylinderParams, SuspensionParams

KINDS = ("unsuspended", "passive", "semi_active", "active")
COMMANDED = ("semi_active", "active")
"""The kinds that take commands (a controller's `suspension`)."""


def cylinder_capacity_n(cylinder: CylinderParams) -> tuple[float, float]:
    """Largest push and pull force of the cylinder at its maximum pressure."""
    bore = math.pi / 4.0 * cylinder.bore_m**2
    annulus = bore - math.pi / 4.0 * cylinder.rod_m**2
    return cylinder.pressure_max_pa * bore, cylinder.pressure_max_pa * annulus


def command_range(
    kind: str, params: SuspensionParams, cylinder: CylinderParams
) -> tuple[float, float]:
    """What a command of `kind` can ask for: damping in [c_min, c_max] N s/m (semi-active) or an
    actuator force within the cylinder's pull and push capacity, N (active)."""
    if kind == "semi_active":
        return params.damping_min_n_s_per_m, params.damping_max_n_s_per_m
    if kind == "active":
        push, pull = cylinder_capacity_n(cylinder)
        return -pull, push
    raise InputError(f"a {kind} suspension takes no commands")


def safe_command(kind: str, params: SuspensionParams, cylinder: CylinderParams) -> float:
    """The command that fails safe: semi-active the mid damping, active no actuator force."""
    low, high = command_range(kind, params, cylinder)
    return 0.5 * (low + high) if kind == "semi_active" else 0.0
