"""The terrain seam: what tyres, the plant and the run loop ask of the ground under the machine.

A terrain is two tracks (left and right wheel tracks, REP 103: x forward, z up) with a height
and a slope at any x along them, over a known extent, and its uniform grid (`grid`). Any class
with these members is a terrain (`TerrainProfile` is the gridded one); a run picks one by name
from `run.options.TERRAIN_CHOICES`.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from xt28_common.errors import InputError

LEFT, RIGHT = 0, 1
"""The two tracks, as indices."""


class TerrainError(InputError):
    """A terrain that cannot be used (malformed, too coarse, too short for the run)."""


class Grid(Protocol):
    """A terrain on a uniform grid, linear between its points: what the compiled tyres read."""

    z_m: np.ndarray
    """Heights (m) of the left and right track (columns) at x0_m + i step_m."""
    x0_m: float
    step_m: float


class Terrain(Protocol):
    name: str
    stationary_from_m: float | None
    """Where its roughness becomes statistically stationary, for the metrics window (None: the
    whole terrain counts, as on a test track of single obstacles)."""

    @property
    def x0_m(self) -> float:
        """Where the terrain starts along x."""
        ...

    @property
    def x_end_m(self) -> float:
        """Where it ends."""
        ...

    def height_slope(self, x_m: float, track: int) -> tuple[float, float]:
        """Height (m) and slope dz/dx at one x on one track: the per-wheel path of the tyres."""
        ...

    def track_heights(self, x_m: np.ndarray, track: int) -> np.ndarray:
        """Heights at an array of x on one track: the vector path of the tyres."""
        ...

    def slopes(self, x_m: np.ndarray, track: int | np.ndarray) -> np.ndarray:
        """dz/dx at an array of x on the given track(s)."""
        ...

    def require_covers(self, x_from_m: float, x_to_m: float) -> None:
        """Raise `TerrainError` unless the terrain spans [x_from_m, x_to_m]."""
        ...

    def grid(self) -> Grid:
        """The terrain on its uniform grid (every look-up above agrees with it)."""
        ...


def ground_height_m(terrain: Terrain, x_m: float) -> float:
    """The ground's height at x, between the two tracks: where a machine standing there is."""
    return 0.5 * sum(terrain.height_slope(x_m, track)[0] for track in (LEFT, RIGHT))
