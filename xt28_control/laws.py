"""Control laws: sky-hook, ground-hook, extended ground-hook (EGH), and EGH with levelling.

EGH after Valášek, Novák, Šika and Vaculín, "Extended ground-hook: new concept of semi-active
control of truck's suspension", Vehicle System Dynamics 27 (1997) 289-303. Per corner, with F the
vertical force between body and wheel that pushes the body up and the wheel down:

    F = -c_sky v_body - k_sky z_body + c_gnd v_wheel + k_gnd z_wheel

v and z are the corner's vertical velocity and drift-free displacement estimates (body at the
pivot, wheel at its centre; `estimator`). The sky-hook terms oppose the body's motion, the
ground-hook terms the wheel's. `skyhook` keeps only the sky terms, `groundhook` only the ground
terms. This is the working form of `xt28-model.md`: the paper's exact form is not public.

L-EGH adds a level controller (the XT28's three-loop levelling): PD loops on the chassis's
heave (ride height from the arm sensors), pitch and roll (from the IMU's orientation and rates)
ask for a heave force and pitch and roll moments, shared out to the six corners by the
pseudo-inverse of the 3x6 map [1; -x_i; y_i] (pitch about +y is nose down, so an upward force at
x_i gives the moment -x_i f about y; roll about +x, moment y_i f): the least-squares share.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from xt28_control.estimator import CornerStates
from xt28_control.gains import ControlGains


def allocation_matrix(corner_x_m: np.ndarray, corner_y_m: np.ndarray) -> np.ndarray:
    """The 3x6 map from corner forces to (heave force, pitch moment, roll moment)."""
    return np.vstack([np.ones(6), -np.asarray(corner_x_m), np.asarray(corner_y_m)])


def allocate(share: np.ndarray, heave_n: float, pitch_n_m: float, roll_n_m: float) -> np.ndarray:
    """Six corner forces that produce the requested heave force and moments (minimum norm).

    `share` is the pseudo-inverse of the allocation matrix (6x3), computed once.
    """
    return share @ np.array([heave_n, pitch_n_m, roll_n_m])


Term = Callable[[np.ndarray, ControlGains, CornerStates, np.ndarray], None]
"""One term of a law: adds its vertical corner forces to `force` (gains, states, the share of
`allocate`)."""


def sky_hook(force: np.ndarray, g: ControlGains, s: CornerStates, share: np.ndarray) -> None:
    """Sky-hook damper and spring on the body's corner motion."""
    force -= g.sky_damping_n_s_per_m * s.body_velocity_m_s
    force -= g.sky_stiffness_n_per_m * s.body_displacement_m


def ground_hook(force: np.ndarray, g: ControlGains, s: CornerStates, share: np.ndarray) -> None:
    """Ground-hook damper and spring on the wheel's motion."""
    force += g.ground_damping_n_s_per_m * s.wheel_velocity_m_s
    force += g.ground_stiffness_n_per_m * s.wheel_displacement_m


def levelling(force: np.ndarray, g: ControlGains, s: CornerStates, share: np.ndarray) -> None:
    """The heave, pitch and roll loops, shared out to the corners."""
    force += level_forces(g, s, share)


def level_forces(g: ControlGains, s: CornerStates, share: np.ndarray) -> np.ndarray:
    """Corner forces of the heave, pitch and roll PD loops (restoring level and ride height)."""
    heave = (
        -g.heave_stiffness_n_per_m * s.ride_height_m
        - g.heave_damping_n_s_per_m * s.ride_height_rate_m_s
    )
    pitch = (
        -g.pitch_stiffness_n_m_per_rad * s.pitch_rad
        - g.pitch_damping_n_m_s_per_rad * s.pitch_rate_rad_s
    )
    roll = (
        -g.roll_stiffness_n_m_per_rad * s.roll_rad
        - g.roll_damping_n_m_s_per_rad * s.roll_rate_rad_s
    )
    return allocate(share, heave, pitch, roll)


LAWS: dict[str, tuple[Term, ...]] = {
    "passive": (),
    "skyhook": (sky_hook,),
    "groundhook": (ground_hook,),
    "egh": (sky_hook, ground_hook),
    "l_egh": (sky_hook, ground_hook, levelling),
}
"""The strategies by name, each the sum of its terms in this order: every choice of a strategy
(command line, controller node, design spaces) is one of these; a new law is its terms here."""
STRATEGIES = tuple(LAWS)


def corner_forces(strategy: str, g: ControlGains, s: CornerStates, share: np.ndarray) -> np.ndarray:
    """Desired vertical corner forces of a strategy (zeros for passive); `share` as `allocate`."""
    force = np.zeros(6)
    for term in LAWS[strategy]:
        term(force, g, s, share)
    return force
