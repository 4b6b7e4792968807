"""The kinds of suspension: whether the arms swing, and what a command to one means.

`semi_active` takes a damping coefficient (N s/m), `active` an actuator force (N, push > 0,
which lowers the wheel); `unsuspended` and `passive` take none. The safe command is what the
machine falls back to when its controller fails.

A kind is an object: names (a command-line choice, a parameter, a design space's YAML) become
one with `suspension_kind` at the boundary, and code below asks the kind, never its name. A new
kind is a class here and a line in `SUSPENSIONS`, its element (`xt28_sim.physics.suspension`)
and, if it takes commands, its realisation (`xt28_control.controller`).
"""

from __future__ import annotations

import math

from xt28_common import topics
from xt28_common.errors import InputError
from xt28_common.topics import Topic
from xt28_sim.model.params import CylinderParams, SuspensionParams


def cylinder_capacity_n(cylinder: CylinderParams) -> tuple[float, float]:
    """Largest push and pull force of the cylinder at its maximum pressure."""
    bore = cylinder.piston_area_m2
    annulus = bore - math.pi / 4.0 * cylinder.rod_m**2
    return cylinder.pressure_max_pa * bore, cylinder.pressure_max_pa * annulus


class SuspensionKind:
    """A kind of suspension; the base takes no commands."""

    name = ""
    label = ""
    """As a table names it."""
    suspended = True
    """The arms swing (else they are fixed at their static angle)."""
    levels = False
    """It re-sets its preload to the payload (a passive spring cannot)."""
    holds_force = False
    """Its commands can hold a static force (an actuator can, a damper cannot)."""
    hydraulic = False
    """Its cylinders are a hydraulic circuit whose power and energy a run reports (the paper's
    linear elements are not)."""
    command_topic: Topic | None = None
    """Where its commands come (None: it takes none)."""
    command_quantity = ""
    command_unit = ""

    @property
    def commanded(self) -> bool:
        return self.command_topic is not None

    def command_range(
        self, params: SuspensionParams, cylinder: CylinderParams
    ) -> tuple[float, float]:
        """What a command can ask for, in `command_unit`."""
        raise InputError(f"a {self.name} suspension takes no commands")

    def safe_command(self, params: SuspensionParams, cylinder: CylinderParams) -> float:
        """The command that fails safe."""
        raise InputError(f"a {self.name} suspension takes no commands")

    def __reduce__(self):
        return suspension_kind, (self.name,)  # a worker process gets the same object

    def __repr__(self) -> str:
        return f"<suspension {self.name}>"

    def __str__(self) -> str:
        return self.name


class Unsuspended(SuspensionKind):
    """No suspension: the arms fixed at their static angle."""

    name, label, suspended = "unsuspended", "Unsuspended", False


class Passive(SuspensionKind):
    """A spring and a damper in each cylinder."""

    name, label = "passive", "Passive"


class Hydropneumatic(SuspensionKind):
    """A gas spring and an orifice damper in each cylinder: its oil through a line and an
    orifice to a gas accumulator, with a relief valve (the machine file's `suspension` group has
    its own entries). Charged and precharged at rest for the run's payload, it does not level:
    the machine sags empty or full."""

    name, label, hydraulic = "hydropneumatic", "Hydro-pneumatic", True


class SemiActive(SuspensionKind):
    """A spring and a damper whose coefficient is commanded (N s/m, in [c_min, c_max]).

    Safe: the mid damping."""

    name, label, levels = "semi_active", "Semi-active", True
    command_topic = topics.DAMPING_COMMAND
    command_quantity, command_unit = "damping coefficient", "N s/m"

    def command_range(self, params, cylinder):
        return params.damping_min_n_s_per_m, params.damping_max_n_s_per_m

    def safe_command(self, params, cylinder):
        low, high = self.command_range(params, cylinder)
        return 0.5 * (low + high)


class SemiActiveHydraulic(SemiActive):
    """The hydro-pneumatic circuit with a proportional valve beside its fixed orifice, set to
    give the commanded damping coefficient (N s/m, in [c_min, c_max]) at the present flow as far
    as the valve's travel lets it (the `suspension` group: the circuit's entries and the
    valve's). Levels, as the semi-active machine does. Safe: the mid damping."""

    name, label, hydraulic = "semi_active_hydraulic", "Semi-active hydraulic", True


class Active(SuspensionKind):
    """An actuator whose force is commanded (N, within the cylinder's capacity), with a spring.

    Safe: no force."""

    name, label, levels, holds_force = "active", "Active", True, True
    command_topic = topics.FORCE_COMMAND
    command_quantity, command_unit = "actuator force", "N"

    def command_range(self, params, cylinder):
        push, pull = cylinder_capacity_n(cylinder)
        return -pull, push

    def safe_command(self, params, cylinder):
        return 0.0


class ActiveHydraulic(Active):
    """The hydro-pneumatic circuit with a servo valve per cylinder that puts oil in from a
    pump's supply or lets it out to tank, so that the gas gives the commanded actuator force (N)
    beyond its charged oil's, as far as the pressures, the valve and the pump's flow let it (the
    `suspension` group: the circuit's entries and the servo's). Safe: no force."""

    name, label, hydraulic = "active_hydraulic", "Active hydraulic", True


UNSUSPENDED, PASSIVE, SEMI_ACTIVE, ACTIVE = Unsuspended(), Passive(), SemiActive(), Active()
HYDROPNEUMATIC, SEMI_ACTIVE_HYDRAULIC = Hydropneumatic(), SemiActiveHydraulic()
ACTIVE_HYDRAULIC = ActiveHydraulic()
SUSPENSIONS: dict[str, SuspensionKind] = {
    k.name: k
    for k in (
        UNSUSPENDED,
        PASSIVE,
        SEMI_ACTIVE,
        ACTIVE,
        HYDROPNEUMATIC,
        SEMI_ACTIVE_HYDRAULIC,
        ACTIVE_HYDRAULIC,
    )
}
KINDS = tuple(SUSPENSIONS)
"""Every kind's name (command-line choices)."""
COMMANDED = tuple(name for name, k in SUSPENSIONS.items() if k.commanded)
"""The names of the kinds that take commands (a controller's `suspension`)."""


def suspension_kind(kind: str | SuspensionKind, commanded: bool = False) -> SuspensionKind:
    """The kind of this name (a kind is itself); `commanded`: one that takes commands."""
    if isinstance(kind, SuspensionKind):
        found = kind
    elif kind in SUSPENSIONS:
        found = SUSPENSIONS[kind]
    else:
        raise InputError(f"unknown suspension {kind!r} ({', '.join(KINDS)})")
    if commanded and not found.commanded:
        raise InputError(f"suspension must be one of {', '.join(COMMANDED)}, got {found.name!r}")
    return found
