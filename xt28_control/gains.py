"""Typed controller parameters: gains and filters with units in their names and valid ranges.

Forces are vertical corner forces (pushing the body up and the wheel down), displacements and
velocities vertical at the corners; moments about the chassis axes, REP 103 (pitch about +y,
positive nose down; roll about +x, positive left side up). The optimiser uses these as design
variables, so each has a documented range and `validated` refuses anything outside it.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from xt28_common.errors import InputError
from xt28_common.ranges import check_fields, ranged


def _gain(low: float, high: float, doc: str) -> Any:
    return ranged(low, high, doc, default=0.0)


@dataclass(frozen=True)
class ControlGains:
    """Extended ground-hook gains per corner, and level-controller gains for the chassis."""

    sky_damping_n_s_per_m: float = _gain(0.0, 1e6, "sky-hook damper on body velocity")
    sky_stiffness_n_per_m: float = _gain(0.0, 1e7, "sky-hook spring on body displacement")
    ground_damping_n_s_per_m: float = _gain(0.0, 1e6, "ground-hook damper on wheel velocity")
    ground_stiffness_n_per_m: float = _gain(0.0, 1e7, "ground-hook spring on wheel displacement")
    heave_stiffness_n_per_m: float = _gain(0.0, 1e7, "level: heave spring on ride height")
    heave_damping_n_s_per_m: float = _gain(0.0, 1e7, "level: heave damper")
    pitch_stiffness_n_m_per_rad: float = _gain(0.0, 1e8, "level: pitch spring")
    pitch_damping_n_m_s_per_rad: float = _gain(0.0, 1e8, "level: pitch damper")
    roll_stiffness_n_m_per_rad: float = _gain(0.0, 1e8, "level: roll spring")
    roll_damping_n_m_s_per_rad: float = _gain(0.0, 1e8, "level: roll damper")
    highpass_hz: float = _gain(0.01, 2.0, "corner of the drift-free integrators")
    force_rate_limit_n_per_s: float = _gain(1e3, 1e10, "largest change of a force command")
    damping_rate_limit_n_s_per_m_per_s: float = _gain(
        1e3, 1e12, "largest change of a damping command"
    )

    def validated(self) -> ControlGains:
        check_fields(self, "gain ")
        return self

    def replace(self, **changes: float) -> ControlGains:
        unknown = sorted(set(changes) - {f.name for f in dataclasses.fields(self)})
        if unknown:
            raise InputError(f"unknown gain {unknown[0]!r}")
        return dataclasses.replace(self, **changes).validated()


DEFAULT_GAINS = ControlGains(
    sky_damping_n_s_per_m=40e3,
    sky_stiffness_n_per_m=0.0,
    ground_damping_n_s_per_m=4e3,
    ground_stiffness_n_per_m=0.0,
    heave_stiffness_n_per_m=100e3,
    heave_damping_n_s_per_m=50e3,
    pitch_stiffness_n_m_per_rad=1.0e6,
    pitch_damping_n_m_s_per_rad=0.8e6,
    roll_stiffness_n_m_per_rad=0.5e6,
    roll_damping_n_m_s_per_rad=0.16e6,
    highpass_hz=0.1,
    force_rate_limit_n_per_s=2e6,
    damping_rate_limit_n_s_per_m_per_s=50e6,
).validated()
"""Starting values: sky-hook near half the body's critical damping per corner, light ground-hook,
level loops of the same order as the suspension's own pitch and roll stiffness and damping."""
