"""A picture of a terrain: its profile, and the PSD of both tracks against the ISO 8608 classes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy import signal

from xt28_sim.terrain.iso8608 import CLASS_GD_N0_M3, N0_CYCLES_PER_M
from xt28_sim.terrain.profile import TerrainProfile
from xt28_sim.terrain.surface import LEFT, RIGHT


def welch_psd(profile: TerrainProfile, skip_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """One-sided displacement PSD (m³) of both tracks from `skip_m` on, at n in cycles/m."""
    z = profile.z_m[round(skip_m / profile.step_m) :]
    nperseg = min(z.shape[0], 2 ** int(np.log2(max(z.shape[0] // 8, 16))))
    n, psd = signal.welch(z, fs=1.0 / profile.step_m, nperseg=nperseg, axis=0)
    return n[1:], psd[1:]


TRACK_COLOURS = {LEFT: "C0", RIGHT: "C3"}
"""One colour per track, in the profile and the PSD alike."""


def title_of(profile: TerrainProfile) -> str:
    """The profile's name, a file by its name only (not the folder it was read from)."""
    return Path(profile.name).name if "/" in profile.name else profile.name


def plot_terrain(
    profile: TerrainProfile, path: Path, skip_m: float = 0.0, title: str | None = None
) -> None:
    """Write a PNG: profile on top, PSD of both tracks with the ISO 8608 class bands below;
    `title` (default: the profile's name) heads both."""
    import matplotlib.pyplot as plt

    fig = terrain_figure(profile, skip_m, title)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def terrain_figure(profile: TerrainProfile, skip_m: float = 0.0, title: str | None = None):
    """The figure of `plot_terrain` (matplotlib, Agg)."""
    title = title or title_of(profile)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_z, ax_psd) = plt.subplots(2, 1, figsize=(9, 8), height_ratios=[1, 2])
    x = profile.x_m
    for track, label in ((LEFT, "left track"), (RIGHT, "right track")):
        ax_z.plot(x, profile.z_m[:, track], lw=0.7, color=TRACK_COLOURS[track], label=label)
    ax_z.set(xlabel="x (m)", ylabel="z (m)", title=title)
    ax_z.legend(loc="upper right")
    n, psd = welch_psd(profile, skip_m)
    band = np.geomspace(max(n[0], 1e-3), n[-1], 200)
    for i, (name, gd0) in enumerate(CLASS_GD_N0_M3.items()):
        shape = (band / N0_CYCLES_PER_M) ** -2.0
        ax_psd.fill_between(band, gd0 / 2 * shape, gd0 * 2 * shape, color=f"C{i % 10}", alpha=0.12)
        ax_psd.text(band[0] * 1.1, gd0 * shape[0], name, fontsize=9, va="center")
    for track, label in ((LEFT, "left track (Welch)"), (RIGHT, "right track (Welch)")):
        ax_psd.loglog(n, psd[:, track], lw=0.8, color=TRACK_COLOURS[track], label=label)
    ax_psd.set(
        xlabel="spatial frequency n (cycles/m)",
        ylabel="Gd(n) (m³)",
        title=f"{title}: displacement PSD against the ISO 8608 classes A-H (bands: half to double)",
    )
    ax_psd.set_ylim(max(psd[psd > 0].min(), 1e-12), None)
    ax_psd.legend(loc="lower left")
    return fig
