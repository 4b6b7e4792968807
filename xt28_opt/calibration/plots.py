"""A calibration's plots: the fitted features, the spectra and the time series, data against
model (matplotlib, no display needed)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from xt28_opt.calibration.features import spectrum
from xt28_opt.calibration.measurement import SIGNALS, Measurement


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    return plt


def _grid(plt, n: int, width: float = 5.0, height: float = 3.2):
    cols = min(3, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    return fig, axes.ravel()[:n]


def features_plot(path: Path, rows: list[dict], group_of) -> None:
    """Each residual's data and model values (start and calibrated), grouped by `group_of`."""
    plt = _pyplot()
    groups: dict[str, list[dict]] = {}
    for row in rows:
        groups.setdefault(group_of(row["residual"]), []).append(row)
    fig, axes = _grid(plt, len(groups))
    for ax, (name, items) in zip(axes, groups.items(), strict=True):
        x = np.arange(len(items))
        for key, style, label in (("data", "ko", "data"), ("model_start", "C1x", "start"),
                                  ("model", "C0+", "calibrated")):  # fmt: skip
            ax.plot(x, [np.nan if r[key] is None else r[key] for r in items], style, label=label)
        ax.set_yscale("log")
        labels = [r["residual"].removeprefix(name).strip() for r in items]
        ax.set_xticks(x, labels, rotation=90, fontsize=6)
        ax.set_title(name, fontsize=9)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def spectra_plot(path: Path, data: Measurement, model: Measurement, noise: dict) -> None:
    """Each channel's spectrum (the seat's weighted), data against the calibrated model (its
    spectrum with the data's sensor noise added, as fitted)."""
    plt = _pyplot()
    panels = [(name, k) for name in data.channels if name != "wheel_load" and name in
              model.channels for k in range(len(SIGNALS[name].columns))]  # fmt: skip
    fig, axes = _grid(plt, len(panels), 4.2, 2.8)
    for ax, (name, k) in zip(axes, panels, strict=True):
        sides = ((data, "k-", "data", 0.0), (model, "C0--", "model", noise.get(name, 0.0)))
        top = 0.0
        for measurement, style, label, sigma in sides:
            f, psd = spectrum(name, measurement.channels[name], sigma)
            ax.loglog(f[1:], psd[1:, k], style, lw=1, label=label)
            top = max(top, float(psd[1:, k].max()))
        ax.set_xlim(0.3, 80.0 if name == "seat" else 25.0)
        ax.set_ylim(top * 1e-9, top * 3.0)  # nine decades: what a band fit can see
        ax.set_title(f"{name} {SIGNALS[name].columns[k]}", fontsize=9)
        ax.set_xlabel("Hz", fontsize=7)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def timeseries_plot(path: Path, series: dict[str, Measurement]) -> None:
    """The seat's vertical acceleration, the front-left arm angle and wheel load of each
    measurement (label -> measurement), where it has them."""
    plt = _pyplot()
    wanted = [
        ("seat", 2, "seat z, m/s²"),
        ("arm_angle", 0, "arm fl, rad"),
        ("wheel_load", 0, "wheel load fl, N"),
        ("chassis_rate", 1, "pitch rate, rad/s"),
    ]
    shown = [w for w in wanted if any(w[0] in m.channels for m in series.values())]
    fig, axes = plt.subplots(len(shown), 1, figsize=(10, 2.2 * len(shown)), squeeze=False)
    for ax, (name, k, label) in zip(axes[:, 0], shown, strict=True):
        for (who, measurement), style in zip(series.items(), ("k-", "C0--", "C1:"), strict=False):
            if name in measurement.channels:
                channel = measurement.channels[name]
                ax.plot(channel.t_s, channel.values[:, k], style, lw=0.8, label=who)
        ax.set_ylabel(label, fontsize=8)
    axes[0, 0].legend(fontsize=7)
    axes[-1, 0].set_xlabel("t, s (from the first sample)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
