"""A tyre model on a quasi-static rig: what it does over an obstacle, rolled slowly.

- `effective_road`: the wheel at its nominal load over each x, and the effective road plane that
  load and its direction imply (height and slope: the plane on which a level-ground tyre of the
  same model would give the same force), the quantity the enveloping literature compares.
- `fixed_height_forces`: vertical and longitudinal force at a fixed axle height over each x,
  the cleat test of tyre measurements.

Both hold the wheel still (no slip forces) and read the model through its `forces`, so any
`TireModel` can be put on the rig.
"""

from __future__ import annotations

import numpy as np

from xt28_sim.physics.tires import TireModel

BISECTIONS = 50
"""Halvings of the wheel-height bracket (1 m wide): to 1e-15 m."""


def _forces_at(tire: TireModel, x_m: np.ndarray, z_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(fx, fz) on still wheels with centres at (x, z), as many at a time as the model has."""
    fx, fz = np.empty(x_m.size), np.empty(x_m.size)
    wheels = len(tire.tracks)
    for first in range(0, x_m.size, wheels):
        x, z = x_m[first : first + wheels], z_m[first : first + wheels]
        n = x.size
        x, z = np.pad(x, (0, wheels - n), mode="edge"), np.pad(z, (0, wheels - n), mode="edge")
        out = tire.forces([(a, 0.0, b) for a, b in zip(x, z, strict=True)],
                          [(0.0,) * 3] * wheels, [0.0] * wheels)  # fmt: skip
        fx[first : first + n], fz[first : first + n] = out.fx[:n], out.fz[:n]
    return fx, fz


def effective_road(
    tire: TireModel, radius_m: float, x_m: np.ndarray, load_n: float
) -> tuple[np.ndarray, np.ndarray]:
    """Effective road height (m, above level ground) and slope under the wheel centre at each x,
    with the wheel carrying `load_n` vertically. Both track rows see the same terrain here."""
    x = np.asarray(x_m, dtype=float)
    low, high = np.full(x.size, -0.5), np.full(x.size, 0.5 + radius_m)
    for _ in range(BISECTIONS):
        mid = 0.5 * (low + high)
        _, fz = _forces_at(tire, x, mid)
        low, high = np.where(fz > load_n, mid, low), np.where(fz > load_n, high, mid)
    z = 0.5 * (low + high)
    fx, fz = _forces_at(tire, x, z)
    slope = -fx / fz
    deflection = tire.static_deflection_m(np.hypot(fx, fz))
    return z - (radius_m - deflection) * np.sqrt(1.0 + slope * slope), slope


def fixed_height_forces(
    tire: TireModel, x_m: np.ndarray, centre_z_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """(fx, fz) with the wheel centre held at centre_z_m over each x."""
    x = np.asarray(x_m, dtype=float)
    return _forces_at(tire, x, np.full(x.size, centre_z_m))
