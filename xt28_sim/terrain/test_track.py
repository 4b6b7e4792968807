"""A Skogforsk-style hard-ground test track: rounded wooden obstacles on a level track.

The real track (Skogforsk, "Mobil provbana för standardiserad vibrationsmätning", Resultat nr 2,
2007) is not public; this is a documented approximation, shipped as `data/test_track.csv`. Its
assumptions are in `data/test_track.md`. A measured profile in the same CSV format replaces it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from xt28_sim.terrain.profile import TerrainProfile
from xt28_sim.terrain.surface import LEFT, RIGHT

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


def build_test_track() -> TerrainProfile:
    """The approximated track from `OBSTACLES`, x from 0 to 30 m on a 0.01 m grid."""
    x = STEP_M * np.arange(round(LENGTH_M / STEP_M) + 1)
    z = np.zeros((x.size, 2))
    for ob in OBSTACLES:
        u = (x - ob.centre_m) / ob.length_m
        bump = np.where(np.abs(u) < 0.5, ob.height_m * np.cos(math.pi * u) ** 2, 0.0)
        for track in ob.tracks:
            z[:, track] += bump
    return TerrainProfile(0.0, STEP_M, np.round(z, 6), "Skogforsk-style test track")


def shipped_test_track_path() -> Path:
    return Path(str(resources.files("xt28_sim") / "data" / DATA_FILE))


def load_test_track() -> TerrainProfile:
    """The shipped test-track profile."""
    return TerrainProfile.from_csv(shipped_test_track_path())
