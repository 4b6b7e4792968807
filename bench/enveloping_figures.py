"""The figures of docs/validation.md's enveloping checks, and the figures behind them.

Each tyre model on the quasi-static rig (`xt28_sim.physics.tire_rig`) over the steps and logs of
test/tandem_cam.py, against the tandem elliptical cam construction built there independently:
the effective road height and slope at the static load, and the forces at a fixed axle height
over the 0.15 x 0.50 m log. Writes docs/img/enveloping_road.png and docs/img/enveloping_cleat.png
and prints the largest deviations. Not a speed benchmark; about 20 s.
Run: `python bench/enveloping_figures.py`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "test"))
from measured import add_record_option, record  # noqa: E402
from tandem_cam import OBSTACLES, obstacle, tandem_cam_road  # noqa: E402

from xt28_sim.model.geometry import G_M_S2, Geometry  # noqa: E402
from xt28_sim.model.params import load_params  # noqa: E402
from xt28_sim.physics.tire_rig import effective_road, fixed_height_forces  # noqa: E402
from xt28_sim.physics.tires import make_tire  # noqa: E402
from xt28_sim.terrain.surface import LEFT  # noqa: E402

MODELS = {"enveloping": "enveloping (tandem cam)", "radial_springs": "radial springs",
          "point": "point"}  # fmt: skip
STYLES = {"enveloping": "-", "radial_springs": "--", "point": ":"}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_record_option(parser)
    args = parser.parse_args()
    results: dict = {"road": {}, "cleat": {}}
    params = load_params()
    p, cams = params.tire, params.model("tire", "enveloping")
    load = Geometry(params).total_mass_kg * G_M_S2 / 6.0
    x = np.arange(-1.4, 1.4, 0.01)
    fig, axes = plt.subplots(2, len(OBSTACLES), figsize=(3.0 * len(OBSTACLES), 5.5), sharex=True)
    for column, name in enumerate(OBSTACLES):
        profile = obstacle(name)
        h = OBSTACLES[name][1]
        ref = tandem_cam_road(profile, x, p.radius_m, load / p.vertical_stiffness_n_per_m,
                              cams.cam_shift, cams.cam_length_per_radius,
                              cams.cam_height_per_radius, cams.cam_order)  # fmt: skip
        top, bottom = axes[0, column], axes[1, column]
        top.plot(x, profile.along(x, LEFT)[0], color="0.75", lw=3, label="profile")
        top.plot(x, ref[0], color="k", lw=1, label="tandem cam (reference)")
        bottom.plot(x, ref[1], color="k", lw=1)
        deviations = []
        for kind, label in MODELS.items():
            tire = make_tire(kind, params, profile, 0.002, load)
            height, slope = effective_road(tire, p.radius_m, x, load)
            top.plot(x, height, STYLES[kind], label=label)
            bottom.plot(x, slope, STYLES[kind])
            dh = np.max(np.abs(height - ref[0])) / h
            ds = np.max(np.abs(slope - ref[1])) / np.max(np.abs(ref[1]))
            deviations.append(f"{kind} {100 * dh:.1f} % / {100 * ds:.1f} %")
            results["road"].setdefault(name, {})[kind] = {
                "height_deviation": float(dh), "slope_deviation": float(ds),
                "peak_height_m": float(np.max(height)), "reference_peak_height_m": float(
                    np.max(ref[0]))}  # fmt: skip
        print(f"{name}: largest deviation in height (of h) / slope (of the largest): "
              + "; ".join(deviations))  # fmt: skip
        top.set_title(name, fontsize=9)
        bottom.set_xlabel("wheel centre x (m)")
    axes[0, 0].set_ylabel("effective height (m)")
    axes[1, 0].set_ylabel("effective slope")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "img" / "enveloping_road.png", dpi=90)

    profile = obstacle("cleat 0.15 x 0.50 m")
    x = np.linspace(-1.5, 1.5, 301)
    fig, (vertical, longitudinal) = plt.subplots(1, 2, figsize=(10, 3.5), sharex=True)
    for kind, label in MODELS.items():
        tire = make_tire(kind, params, profile, 0.002, load)
        height = p.radius_m - float(tire.static_deflection_m(np.array([load]))[0])
        fx, fz = fixed_height_forces(tire, x, height)
        vertical.plot(x, fz / 1e3, STYLES[kind], label=label)
        results["cleat"][kind] = {"peak_vertical_per_static": float(np.max(fz) / load)}
        longitudinal.plot(x, fx / 1e3, STYLES[kind], label=label)
    vertical.set(xlabel="wheel centre x (m)", ylabel="vertical force (kN)",
                 title="0.15 x 0.50 m log, fixed axle height")  # fmt: skip
    longitudinal.set(xlabel="wheel centre x (m)", ylabel="longitudinal force (kN)")
    vertical.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "img" / "enveloping_cleat.png", dpi=90)
    if args.record:
        record("enveloping_figures", results)


if __name__ == "__main__":
    main()
