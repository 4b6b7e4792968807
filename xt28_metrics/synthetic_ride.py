"""A synthetic forwarder ride record (seat accelerations and six wheel loads) for the demo.

Not a simulation: random body modes (bounce about 1.5 Hz, pitch and roll about 0.8 Hz, seen at
the seat as x, y, z accelerations) with a log crossing every few seconds, and wheel loads of a
27 t machine (about 44 kN static per wheel) that follow the same excitation and lift off when it
is strong. Reproducible from its seed. Used until the simulator produces real records.
"""

from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path

import numpy as np
from scipy import signal

from xt28_metrics.gravity import G_M_S2

STATIC_WHEEL_LOAD_N = 27_000.0 * G_M_S2 / 6.0
WHEELS = ("fl", "fr", "ml", "mr", "rl", "rr")
SPEED_M_S = 0.5


def _resonant_noise(rng: np.random.Generator, n: int, fs_hz: float, f_hz: float, zeta: float):
    """Unit-r.m.s. white noise through a base-excited second-order mode at f_hz."""
    w = 2.0 * math.pi * f_hz
    b, a = signal.bilinear([2.0 * zeta * w, w**2], [1.0, 2.0 * zeta * w, w**2], fs=fs_hz)
    x = signal.lfilter(b, a, rng.standard_normal(n))
    return x / np.sqrt(np.mean(x**2))


def synthetic_ride(duration_s: float = 60.0, fs_hz: float = 500.0, seed: int = 28) -> dict:
    """Columns t (s), ax, ay, az (m/s², seat, REP 103 axes, gravity removed) and wheel loads (N)."""
    rng = np.random.default_rng(seed)
    n = round(duration_s * fs_hz)
    t = np.arange(n) / fs_hz
    bounce = _resonant_noise(rng, n, fs_hz, 1.5, 0.25)
    pitch = _resonant_noise(rng, n, fs_hz, 0.8, 0.2)
    roll = _resonant_noise(rng, n, fs_hz, 0.8, 0.2)
    shocks = np.zeros(n)
    for start in np.arange(2.0, duration_s - 1.0, 4.0) + rng.uniform(0.0, 2.0, size=1):
        i0, width = round(start * fs_hz), round(0.15 * fs_hz)
        shocks[i0 : i0 + width] += np.sin(np.pi * np.arange(width) / width)
    chatter = signal.lfilter(
        *signal.butter(2, [8.0, 20.0], "bandpass", fs=fs_hz), rng.standard_normal(n)
    )
    columns = {
        "t": t,
        "ax": 0.9 * pitch + 0.10 * chatter,
        "ay": 0.9 * roll + 0.10 * chatter[::-1],
        "az": 1.4 * bounce + 4.0 * shocks + 0.25 * chatter,
    }
    signs = {"l": 1.0, "r": -1.0}
    arm_x_m = {"f": 2.3, "m": 0.0, "r": -2.3}
    for wheel in WHEELS:
        lever = arm_x_m[wheel[0]] / 2.3
        dynamic = 0.18 * bounce + 0.12 * lever * pitch + 0.12 * signs[wheel[1]] * roll
        delay = round((2.3 - arm_x_m[wheel[0]]) / SPEED_M_S * fs_hz)  # same logs, later axles
        dynamic += 0.9 * np.concatenate([np.zeros(delay), shocks[: n - delay]])
        columns[f"load_{wheel}"] = np.maximum(STATIC_WHEEL_LOAD_N * (1.0 + dynamic), 0.0)
    return columns


def write_csv(path: Path, columns: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(columns)
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(names)
        writer.writerows(zip(*(np.round(columns[c], 6) for c in names), strict=True))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path, help="CSV file to write")
    parser.add_argument("--duration", type=float, default=60.0, help="seconds (default 60)")
    parser.add_argument("--seed", type=int, default=28)
    args = parser.parse_args()
    write_csv(args.out, synthetic_ride(args.duration, seed=args.seed))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
