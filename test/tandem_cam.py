"""Schmeitz's tandem elliptical cam effective road, built from the literature's equations
independently of the simulator's tyre (a brute-force search on a fine grid), and the obstacles
the enveloping checks use. The checks (test/integration/test_enveloping_tire.py) and the
figures of docs/validation.md (bench/enveloping_figures.py) compare the tyre models with it.

A cam of semi-axes a (along x) and b (along z) and order c has its lower contour at
z(u) = b (1 - (1 - |u / a|^c)^(1 / c)) above its lowest point, u from its centre. Resting on a
profile h(x) with its centre over x_c, its lowest point is at max over u of h(x_c + u) - z(u).
Two cams, l_s apart (l_s = shift x the static contact length), give the effective height (the
mean of theirs) and slope (their difference over l_s) under the wheel centre between them.
"""

from __future__ import annotations

import math

import numpy as np

from xt28_sim.terrain.profile import TerrainProfile

GRID_M = 0.001


def cam_lowest_point(profile: TerrainProfile, centre_x_m: float, a_m: float, b_m: float,
                     order: float) -> float:  # fmt: skip
    u = np.arange(-a_m, a_m + GRID_M / 2, GRID_M)
    contour = b_m * (1.0 - np.clip(1.0 - np.abs(u / a_m) ** order, 0.0, 1.0) ** (1.0 / order))
    return float(np.max(profile.along(centre_x_m + u, 0)[0] - contour))


def tandem_cam_road(profile: TerrainProfile, x_m: np.ndarray, radius_m: float,
                    static_deflection_m: float, shift: float, length: float, height: float,
                    order: float) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """(effective height, effective slope) under wheel centres at x_m."""
    contact = 2.0 * math.sqrt(2.0 * radius_m * static_deflection_m - static_deflection_m**2)
    base = shift * contact
    a, b = length * radius_m, height * radius_m
    rear = np.array([cam_lowest_point(profile, x - base / 2, a, b, order) for x in x_m])
    front = np.array([cam_lowest_point(profile, x + base / 2, a, b, order) for x in x_m])
    return 0.5 * (rear + front), (front - rear) / base


OBSTACLES = {  # name: (kind, height m, length m): steps, and the test track's three log sizes
    "step 0.05 m": ("step", 0.05, 0.0),
    "step 0.10 m": ("step", 0.10, 0.0),
    "step 0.20 m": ("step", 0.20, 0.0),
    "cleat 0.10 x 0.40 m": ("cleat", 0.10, 0.40),
    "cleat 0.15 x 0.50 m": ("cleat", 0.15, 0.50),
    "cleat 0.20 x 0.60 m": ("cleat", 0.20, 0.60),
}


def obstacle(name: str) -> TerrainProfile:
    """An obstacle at x = 0 on both tracks, on a 5 mm grid: a step up, or a rounded log (the
    test track's h cos²(pi x / length))."""
    kind, h, length = OBSTACLES[name]
    x = np.arange(-3.0, 3.0 + 1e-9, 0.005)
    if kind == "step":
        z = np.where(x >= 0.0, h, 0.0)
    else:
        u = x / length
        z = np.where(np.abs(u) < 0.5, h * np.cos(math.pi * u) ** 2, 0.0)
    return TerrainProfile(-3.0, 0.005, np.column_stack([z, z]), name)
