"""Two-track terrain profile: ground height under the left and right wheel tracks.

A profile is a CSV `x, z_left, z_right` in metres, x increasing (REP 103: x forward, z up).
Internally it lives on a uniform grid so that a height look-up is one index computation; a
measured profile with uneven spacing is resampled linearly onto its finest spacing. Every terrain
gives its `grid()`, a profile: the compiled tyres read the ground through `uniform_lookup`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from xt28_common.csv_table import read_columns
from xt28_common.errors import CsvError
from xt28_sim.model.compiled import uniform_lookup
from xt28_sim.terrain.surface import LEFT, RIGHT, TerrainError

MAX_STEP_M = 0.05
"""Coarsest grid accepted: a wheel's footprint must see the profile's shape."""
COLUMNS = ("x", "z_left", "z_right")


@dataclass(frozen=True)
class TerrainProfile:
    """A `Terrain` on a grid: heights `z_m[:, LEFT]`, `z_m[:, RIGHT]` at x0_m + i * step_m."""

    x0_m: float
    step_m: float
    z_m: np.ndarray
    name: str = "profile"
    stationary_from_m: float | None = None
    """Where the roughness is statistically stationary (an ISO 8608 profile past its level start
    and fade-in); None: the whole profile is."""

    def __post_init__(self) -> None:
        if self.z_m.ndim != 2 or self.z_m.shape[1] != 2 or self.z_m.shape[0] < 2:
            raise TerrainError(f"{self.name}: heights must have shape (n >= 2, 2)")
        if not np.all(np.isfinite(self.z_m)):
            raise TerrainError(f"{self.name}: heights contain NaN or infinite values")
        if not (0.0 < self.step_m <= MAX_STEP_M):
            raise TerrainError(
                f"{self.name}: grid step {self.step_m:g} m, must be in (0, {MAX_STEP_M:g}] m"
            )
        object.__setattr__(self, "z_m", np.ascontiguousarray(self.z_m, dtype=float))
        object.__setattr__(self, "_grid", self.x_m)

    @property
    def x_m(self) -> np.ndarray:
        return self.x0_m + self.step_m * np.arange(self.z_m.shape[0])

    @property
    def x_end_m(self) -> float:
        return self.x0_m + self.step_m * (self.z_m.shape[0] - 1)

    def _cell(self, x_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Grid cell index and fraction along it of each x, clamped to the profile's ends."""
        last = self.z_m.shape[0] - 1
        u = np.clip((np.asarray(x_m, dtype=float) - self.x0_m) / self.step_m, 0.0, last)
        i = np.minimum(u.astype(np.intp), last - 1)
        return i, u - i

    def track_heights(self, x_m: np.ndarray, track: int) -> np.ndarray:
        """Heights at any array of x on one track (np.interp: the fast vector path)."""
        return np.interp(x_m, self._grid, self.z_m[:, track])

    def slopes(self, x_m: np.ndarray, track: int | np.ndarray) -> np.ndarray:
        """dz/dx of the linear interpolant at x on the given track(s)."""
        i, _ = self._cell(x_m)
        return (self.z_m[i + 1, track] - self.z_m[i, track]) / self.step_m

    def height_slope(self, x_m: float, track: int) -> tuple[float, float]:
        """Height and slope at one x on one track, as the tyres see them."""
        return uniform_lookup(self.z_m, self.x0_m, self.step_m, float(x_m), int(track))

    def grid(self) -> TerrainProfile:
        return self

    def require_covers(self, x_from_m: float, x_to_m: float) -> None:
        """Raise unless the profile spans [x_from_m, x_to_m] (a run must stay on it)."""
        if x_from_m < self.x0_m - 1e-9 or x_to_m > self.x_end_m + 1e-9:
            raise TerrainError(
                f"{self.name}: spans x = {self.x0_m:g} to {self.x_end_m:g} m, but the run "
                f"needs {x_from_m:g} to {x_to_m:g} m (profile too short for the run)"
            )

    @classmethod
    def from_samples(
        cls, x_m: np.ndarray, z_left_m: np.ndarray, z_right_m: np.ndarray, name: str = "profile"
    ) -> TerrainProfile:
        """A profile from samples at increasing x, resampled to a uniform grid if uneven."""
        x = np.asarray(x_m, dtype=float)
        z = np.column_stack([z_left_m, z_right_m]).astype(float)
        if x.size < 2:
            raise TerrainError(f"{name}: needs at least two samples")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(z))):
            raise TerrainError(f"{name}: contains NaN or infinite values")
        dx = np.diff(x)
        if np.any(dx <= 0.0):
            i = int(np.argmax(dx <= 0.0))
            raise TerrainError(f"{name}: x does not increase at sample {i + 2} ({x[i + 1]:g} m)")
        step = float(np.min(dx))
        if float(np.max(dx)) - step <= 1e-9 * max(1.0, abs(x[-1])):
            return cls(float(x[0]), float((x[-1] - x[0]) / (x.size - 1)), z, name)
        if float(np.max(dx)) > MAX_STEP_M:
            raise TerrainError(f"{name}: gap of {np.max(dx):g} m, more than {MAX_STEP_M:g} m")
        n = math.floor((x[-1] - x[0]) / step + 1e-9) + 1
        grid = x[0] + step * np.arange(n)
        resampled = np.column_stack([np.interp(grid, x, z[:, k]) for k in (LEFT, RIGHT)])
        return cls(float(x[0]), step, resampled, name)

    @classmethod
    def from_csv(cls, path: str | Path) -> TerrainProfile:
        """Load a `x, z_left, z_right` CSV (metres)."""
        try:
            columns = read_columns(path, COLUMNS)
        except CsvError as exc:
            raise TerrainError(str(exc)) from None
        return cls.from_samples(columns["x"], columns["z_left"], columns["z_right"], str(path))

    def to_csv(self, path: str | Path) -> None:
        """Write the profile as `x, z_left, z_right` in metres, to the micrometre."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        table = np.column_stack([self.x_m, self.z_m])
        np.savetxt(path, table, fmt="%.6f", delimiter=",", header=",".join(COLUMNS), comments="")
