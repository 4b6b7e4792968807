"""The hydraulic suspension kinds beside the paper's linear ones: the hydro-pneumatic circuit's
checks against the hand formulas, and what each kind rides like on the study's terrains.

- The gas spring: the linearised stiffness n p A^2 / V at 0, 10 and 14 t of payload against the
  central difference (+-1 mm) of the force the element applies; the sag empty and full (each
  corner's cylinder length at rest, against the design's), beside the linear passive spring's;
  the study's payload margin and 10 degree side-slope roll of both; the heave and pitch modes
  against the linearised estimate (the drop test's rig).
- The ride: the study's track and class F runs (its run conditions, the machine file's
  designs) of each of the paper's linear kinds beside its hydraulic one, the commanded ones under
  L-EGH at its default gains: a_v, a_w per axis, VDV, Nt, the share of corner-steps at a limit
  (the relief open; for the servo valves also a command past the pressures, a valve fully
  open, the pump's flow shared), the stroke used, bump-stop contacts and the hydraulic power.
Run: `python bench/hydraulic_kinds.py [--record]` (writes docs/measured/hydraulic_kinds.json).
"""

from __future__ import annotations

import argparse
import dataclasses
import math

import numpy as np
from measured import add_record_option, record

from xt28_control.controller import SuspensionController
from xt28_metrics.report import a_w_by_direction
from xt28_opt.metric_columns import TARGET_METRICS
from xt28_opt.study.config import preset
from xt28_sim.model.geometry import Geometry
from xt28_sim.model.params import load_params
from xt28_sim.model.suspension_kinds import HYDROPNEUMATIC, PASSIVE
from xt28_sim.physics.load_cases import (
    payload_loads_n,
    payload_margin,
    rest_lengths_m,
    side_slope_roll_rad,
)
from xt28_sim.physics.suspension import make_element
from xt28_sim.run.drop_test import drop_test, rig_params
from xt28_sim.run.runner import Simulator

KINDS = (PASSIVE, HYDROPNEUMATIC)
PAYLOADS_KG = (0.0, 10000.0, 14000.0)
RIDE_METRICS = ("nt_kn", "a_v", "vdv")


def stiffness_check(payload_kg: float) -> dict:
    """The gas spring's linearised stiffness per corner (N/m) and its largest relative
    difference from the central difference of the applied force."""
    params = load_params(overrides=[f"payload.mass_kg={payload_kg}"])
    static = Geometry(params).static_state()
    element = make_element(HYDROPNEUMATIC, params, static.cylinder_length_m,
                           static.cylinder_force_n, params.numerics.physics_step_s)  # fmt: skip
    hold, still, step = np.full(6, np.nan), np.zeros(6), 1e-3
    pushed = element.force(static.cylinder_length_m - step, still, hold)
    pulled = element.force(static.cylinder_length_m + step, still, hold)
    slope = (np.array(pushed) - np.array(pulled)) / (2 * step)
    return {"stiffness_n_per_m": element.k.tolist(),
            "largest_difference": float(np.max(np.abs(slope / element.k - 1.0)))}  # fmt: skip


def statics() -> dict:
    params = load_params()
    static = Geometry(params).static_state()
    out: dict = {"stiffness": {f"{m / 1000:g} t": stiffness_check(m) for m in PAYLOADS_KG}}
    for kind in KINDS:
        sag = {f"{m / 1000:g} t": ((rest_lengths_m(params, kind, payload_loads_n(params, m))
                                    - static.cylinder_length_m) * 1e3).tolist()
               for m in (0.0, params.payload.capacity_kg)}  # fmt: skip
        out[kind.name] = {
            "sag_mm": sag,
            "payload_margin": payload_margin(params, kind),
            "side_slope_roll_deg": math.degrees(side_slope_roll_rad(params, kind,
                                                                    math.radians(10.0))),
        }  # fmt: skip
        modes = [drop_test(mode, rig_params(), drop_m, suspension=kind)
                 for mode, drop_m in ((0, 0.002), (1, 0.02))]  # fmt: skip
        out[kind.name]["modes_hz"] = [{"measured": m, "analytic": a} for m, a in modes]
    return out


RIDES = (
    ("passive", None),
    ("hydropneumatic", None),
    ("semi_active", "l_egh"),
    ("semi_active_hydraulic", "l_egh"),
    ("active", "l_egh"),
    ("active_hydraulic", "l_egh"),
)
"""Each linear kind beside its hydraulic one, the commanded ones under L-EGH (default gains)."""


def ride() -> dict:
    study = preset("full")
    out: dict = {}
    for terrain, options in study.terrains.items():
        for kind, strategy in RIDES:
            controller = None if strategy is None else SuspensionController(strategy)
            config, _ = dataclasses.replace(options, suspension=kind).build(
                record=False, controller=controller)  # fmt: skip
            report = Simulator().run(config).record()
            a_w = a_w_by_direction(report)
            row = {metric: TARGET_METRICS[metric].of(report) for metric in RIDE_METRICS}
            row |= {f"a_w{axis}": a_w[axis] for axis in "xyz"}
            row |= {key: report[key] for key in ("actuator_saturation", "stroke_used_fraction",
                                                  "bump_stop_contacts", "hydraulics")}  # fmt: skip
            out[f"{terrain}, {kind}"] = row
            print(
                f"{terrain:10s} {kind:22s} "
                + "  ".join(f"{k} {v:.4g}" for k, v in row.items() if isinstance(v, float)),
                flush=True,
            )
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_record_option(parser)
    args = parser.parse_args()
    results = {"statics": statics()}
    for name, value in results["statics"].items():
        print(name, value, flush=True)
    results["ride"] = ride()
    if args.record:
        record("hydraulic_kinds", results)


if __name__ == "__main__":
    main()
