"""The force-element seam: what acts about the machine's joints besides gravity and the tyres.

An element adds a torque about each of the six arm pivots from their angles and rates and the
controller's held command, keeping whatever state its hardware has; its per-step work is
compiled (`xt28_sim.model.compiled`). The plant sums its elements
and applies the totals; it knows no
element by name, so a new one (a hydraulic actuator, a friction) is a class here, added to
the plant's element list.

- `CylinderElements`: the suspension cylinders (passive, semi-active or active, see
  `suspension`), their force along the cylinder turned into a pivot torque F dL/dq (virtual
  work);
- `BumpStops`: stiff one-sided torques past the arm travel.

What drives the wheel hubs is the drive seam's (`drives`).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from xt28_sim.model.compiled import compiled, uniform_lookup
from xt28_sim.model.geometry import Geometry
from xt28_sim.model.params import BumpStopParams
from xt28_sim.physics.suspension import SuspensionElement


class ForceElement(Protocol):
    def apply(
        self, q_rad: np.ndarray, rate_rad_s: np.ndarray, command: np.ndarray, torques: np.ndarray
    ) -> None:
        """Add the torque about each of the six joints for this physics step to torques (N m,
        in the joints' positive sense)."""
        ...


class CylinderElements:
    """The six suspension cylinders acting on the arm pivots (torque F dL/dq)."""

    def __init__(self, element: SuspensionElement, geometry: Geometry) -> None:
        self.element = element
        self.table = geometry.cylinder_table()
        self._grid = geometry.TABLE_Q_RAD[:2]
        self.length_m, self.lever_m, self.rate_m_s = np.zeros(6), np.zeros(6), np.zeros(6)
        self.force_n = np.zeros(6)
        """Applied cylinder force of the last step (push > 0), as the load cells read it."""

    def apply(self, q_rad, rate_rad_s, command, torques):
        cylinder_motion(q_rad, rate_rad_s, self.table, *self._grid, self.length_m, self.lever_m,
                        self.rate_m_s)  # fmt: skip
        self.element.apply(self.length_m, self.rate_m_s, command, self.force_n)
        add_products(torques, self.force_n, self.lever_m)


@compiled
def cylinder_motion(q, rate, table, q0, step, length, lever, length_rate):
    """Cylinder length, lever dL/dq and rate dL/dt from the arm angles and rates (the table of
    `Geometry.cylinder_table`)."""
    for i in range(6):
        length[i] = uniform_lookup(table, q0, step, q[i], 0)[0]
        lever[i] = uniform_lookup(table, q0, step, q[i], 1)[0]
        length_rate[i] = lever[i] * rate[i]


@compiled
def add_products(total, a, b):
    """total += a * b, element by element."""
    for i in range(total.size):
        total[i] += a[i] * b[i]


class BumpStops:
    """One-sided stiff torques past the arm coordinates where the cylinder is fully extended
    (low) and fully closed (high); counts each new contact."""

    def __init__(self, params: BumpStopParams, low_rad: float, high_rad: float) -> None:
        self.limits = np.array([low_rad, high_rad, params.stiffness_n_m_per_rad,
                                params.damping_n_m_s_per_rad])  # fmt: skip
        self.active = np.zeros(6, dtype=np.bool_)
        """Which arms touched a stop in the last step."""
        self.contacts = 0
        """New contacts over the run (an arm reaching a stop it did not touch the step before)."""

    def apply(self, q_rad, rate_rad_s, command, torques):
        self.contacts += bump_stop_torques(q_rad, rate_rad_s, self.limits, self.active, torques)


@compiled
def bump_stop_torques(q, rate, limits, active, torques):
    """Add the stops' torques (limits: low and high angle, stiffness, damping); the arms
    touching a stop into active; the number of new contacts."""
    low, high, k, c = limits[0], limits[1], limits[2], limits[3]
    new = 0
    for i in range(6):
        over = q[i] - high if q[i] > high else (q[i] - low if q[i] < low else 0.0)
        touching = over != 0.0
        if touching:
            torque = -k * over - c * rate[i]
            # A stop pushes back, never pulls the arm in.
            torques[i] += min(torque, 0.0) if over > 0.0 else max(torque, 0.0)
            new += not active[i]
        active[i] = touching
    return new
