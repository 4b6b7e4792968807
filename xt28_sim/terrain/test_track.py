"""A Skogforsk-style hard-ground test track: rounded wooden obstacles on a level track.

The real track (Skogforsk, "Mobil provbana för standardiserad vibrationsmätning", Resultat nr 2,
2007) is not public; this is a documented approximation, shipped as `data/test_track.csv`. Its
assumptions are in `data/test_track.md`. A measured profile in the same CSV format replaces it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from xt28_sim.terrain.profile import TerrainProfile
from xt28_sim.terrain.surface import LEFT, RIGHT, TerrainError

STEP_M = 0.01
LENGTH_M = 30.0
DATA_FILE = "test_track.csv"


@dataclass(frozen=True)
class Obstacle:
    """A rounded obstacle: height h cos²(pi (x - centre) / length) over its length."""

    centre_m: float
    height_m: float
    length_m: float
    tracks: tuple[int, ...]


OBSTACLES = (
    Obstacle(6.3, 0.10, 0.40, (LEFT, RIGHT)),
    Obstacle(7.8, 0.15, 0.50, (LEFT,)),
    Obstacle(9.3, 0.15, 0.50, (RIGHT,)),
    Obstacle(10.8, 0.20, 0.60, (LEFT, RIGHT)),
    Obstacle(12.3, 0.12, 0.40, (LEFT,)),
    Obstacle(13.8, 0.18, 0.50, (RIGHT,)),
    Obstacle(15.3, 0.10, 0.40, (LEFT, RIGHT)),
)


HEIGHT_SCALES = (0.1, 3.0)
LENGTH_SCALES = (0.25, 2.5)
"""The obstacles' scale factors a track may be built with: at 2.5 x the longest obstacle (0.6 m)
just fits between its neighbours' centres (1.5 m apart)."""


TRACK_NAME = "Skogforsk-style test track"


def build_test_track(height_scale: float = 1.0, length_scale: float = 1.0) -> TerrainProfile:
    """The approximated track from `OBSTACLES`, x from 0 to 30 m on a 0.01 m grid, every
    obstacle's height and length scaled (its centre kept): the two unknowns of the real track
    that a calibration may fit."""
    for name, value, (low, high) in (("height", height_scale, HEIGHT_SCALES),
                                     ("length", length_scale, LENGTH_SCALES)):  # fmt: skip
        if not (math.isfinite(value) and low <= value <= high):
            raise TerrainError(
                f"the test track's obstacle {name} scale must be in [{low:g}, {high:g}], "
                f"got {value}"
            )
    x = STEP_M * np.arange(round(LENGTH_M / STEP_M) + 1)
    z = np.zeros((x.size, 2))
    for ob in OBSTACLES:
        u = (x - ob.centre_m) / (ob.length_m * length_scale)
        bump = np.where(np.abs(u) < 0.5, ob.height_m * height_scale * np.cos(math.pi * u) ** 2, 0.0)
        for track in ob.tracks:
            z[:, track] += bump
    name = TRACK_NAME
    if (height_scale, length_scale) != (1.0, 1.0):
        name += f" (obstacles x{height_scale:.4g} high, x{length_scale:.4g} long)"
    return TerrainProfile(0.0, STEP_M, np.round(z, 6), name)


def shipped_test_track_path() -> Path:
    return Path(str(resources.files("xt28_sim") / "data" / DATA_FILE))


def load_test_track() -> TerrainProfile:
    """The shipped test-track profile, named as the terrain it is (not by its file)."""
    return dataclasses.replace(TerrainProfile.from_csv(shipped_test_track_path()), name=TRACK_NAME)
