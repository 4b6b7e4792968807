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
ask for a heave force and pitch and roll moments, shared out to the corners by the
pseudo-inverse of the 3 x corners map [1; -x_i; y_i] (pitch about +y is nose down, so an upward
force at x_i gives the moment -x_i f about y; roll about +x, moment y_i f): the least-squares
share.
"""

from __future__ import annotations

import numpy as np

from xt28_control import estimator
from xt28_control.estimator import CornerStates
from xt28_control.gains import ControlGains
from xt28_sim.model.compiled import compiled


def allocation_matrix(corner_x_m: np.ndarray, corner_y_m: np.ndarray) -> np.ndarray:
    """The 3 x corners map from corner forces to (heave force, pitch moment, roll moment)."""
    return np.vstack([np.ones(len(corner_x_m)), -np.asarray(corner_x_m), np.asarray(corner_y_m)])


def allocate(share: np.ndarray, heave_n: float, pitch_n_m: float, roll_n_m: float) -> np.ndarray:
    """Corner forces that produce the requested heave force and moments (minimum norm).

    `share` is the pseudo-inverse of the allocation matrix (corners x 3), computed once.
    """
    return share @ np.array([heave_n, pitch_n_m, roll_n_m])


TERMS = ("sky_hook", "ground_hook", "levelling")
SKY_HOOK, GROUND_HOOK, LEVELLING = range(len(TERMS))
"""The terms a law sums, in this order:
- sky_hook: damper and spring on the body's corner motion;
- ground_hook: damper and spring on the wheel's motion;
- levelling: the heave, pitch and roll PD loops, shared out to the corners."""

LAWS: dict[str, tuple[str, ...]] = {
    "passive": (),
    "skyhook": ("sky_hook",),
    "groundhook": ("ground_hook",),
    "egh": ("sky_hook", "ground_hook"),
    "l_egh": ("sky_hook", "ground_hook", "levelling"),
}
"""The strategies by name, each the sum of its terms: every choice of a strategy (command line,
controller node, design spaces) is one of these; a new law is its terms here."""
STRATEGIES = tuple(LAWS)

GAINS = ("sky_damping_n_s_per_m", "sky_stiffness_n_per_m", "ground_damping_n_s_per_m",
         "ground_stiffness_n_per_m", "heave_stiffness_n_per_m", "heave_damping_n_s_per_m",
         "pitch_stiffness_n_m_per_rad", "pitch_damping_n_m_s_per_rad",
         "roll_stiffness_n_m_per_rad", "roll_damping_n_m_s_per_rad")  # fmt: skip
(SKY_C, SKY_K, GROUND_C, GROUND_K, HEAVE_K, HEAVE_C, PITCH_K, PITCH_C, ROLL_K,
 ROLL_C) = range(len(GAINS))  # fmt: skip
"""The gains `law` takes, in its order."""


def gain_vector(g: ControlGains) -> np.ndarray:
    return np.array([getattr(g, name) for name in GAINS])


def term_flags(strategy: str) -> np.ndarray:
    """Which of TERMS the strategy sums."""
    return np.array([term in LAWS[strategy] for term in TERMS])


@compiled
def law(corners, chassis, gains, terms, share, force):
    """Desired vertical corner forces of the terms flagged in `terms` (TERMS' order) into force,
    from the corner and chassis states (`estimator`), gains (GAINS' order) and `allocate`'s
    share."""
    c_sky, k_sky, c_gnd, k_gnd = gains[SKY_C], gains[SKY_K], gains[GROUND_C], gains[GROUND_K]
    force[:] = 0.0
    if terms[SKY_HOOK]:
        force -= c_sky * corners[:, estimator.BODY_V]
        force -= k_sky * corners[:, estimator.BODY_Z]
    if terms[GROUND_HOOK]:
        force += c_gnd * corners[:, estimator.WHEEL_V]
        force += k_gnd * corners[:, estimator.WHEEL_Z]
    if terms[LEVELLING]:
        heave = (
            -gains[HEAVE_K] * chassis[estimator.RIDE]
            - gains[HEAVE_C] * chassis[estimator.RIDE_RATE]
        )
        pitch = (
            -gains[PITCH_K] * chassis[estimator.PITCH]
            - gains[PITCH_C] * chassis[estimator.PITCH_RATE]
        )
        roll = (
            -gains[ROLL_K] * chassis[estimator.ROLL] - gains[ROLL_C] * chassis[estimator.ROLL_RATE]
        )
        for i in range(force.shape[0]):
            force[i] += share[i, 0] * heave + share[i, 1] * pitch + share[i, 2] * roll


def corner_forces(strategy: str, g: ControlGains, s: CornerStates, share: np.ndarray) -> np.ndarray:
    """Desired vertical corner forces of a strategy (zeros for passive); `share` as `allocate`."""
    force = np.zeros(len(s.lever_m))
    law(*s.arrays(), gain_vector(g), term_flags(strategy), np.ascontiguousarray(share), force)
    return force
