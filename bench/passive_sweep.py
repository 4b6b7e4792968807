"""The passive design space measured on a grid: what a_v and Nt do with the spring and the
damper, and which designs the study's constraints allow (docs/validation.md, "Fronts").

Runs the study's evaluation of each grid point (the test track at 0.5 m/s, point tyre, the
study's translational seat signal and default limits) and prints a_v, Nt, the stroke used and
each violated constraint; then the non-dominated feasible points. About 1 min on one core.
Run: `python bench/passive_sweep.py [--terrain track|iso8608_F] [--n 5]`.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402
from measured import add_record_option, record  # noqa: E402

from xt28_opt.study.config import preset  # noqa: E402
from xt28_opt.study.design_space import load_design_spaces  # noqa: E402
from xt28_opt.study.evaluation import CONSTRAINTS, Task, evaluate  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--terrain", default="track", choices=("track", "iso8608_F"))
    parser.add_argument("--n", type=int, default=5, help="grid points per variable")
    add_record_option(parser)
    args = parser.parse_args()
    config = preset("quick")
    options, space = config.terrains[args.terrain], load_design_spaces()["passive"]
    low, high = space.bounds()
    grid = [np.linspace(lo, hi, args.n) for lo, hi in zip(low, high, strict=True)]
    rows = []
    for spring in grid[0]:
        for damper in grid[1]:
            row = evaluate(Task(space, options, (float(spring), float(damper)), config.limits))
            violated = [c for c in CONSTRAINTS if row[f"g_{c}"] > 0.0]
            rows.append((10**spring, 10**damper, row, violated))
            print(f"k {10**spring:9.3g} N/m  c {10**damper:9.3g} N s/m  a_v {row['a_v_m_s2']:.3f}"
                  f"  Nt {row['nt_kn']:6.1f} kN  stroke {row['stroke_used']:.2f}  "
                  f"{', '.join(violated) or 'feasible'}", flush=True)  # fmt: skip
    feasible = [(k, c, r) for k, c, r, v in rows if not v]
    front = [(k, c, r) for k, c, r in feasible
             if not any(o["a_v_m_s2"] <= r["a_v_m_s2"] and o["nt_kn"] <= r["nt_kn"]
                        and (o["a_v_m_s2"], o["nt_kn"]) != (r["a_v_m_s2"], r["nt_kn"])
                        for _, _, o in feasible)]  # fmt: skip
    print(f"{len(feasible)} of {len(rows)} feasible; non-dominated among them:")
    for k, c, r in sorted(front, key=lambda t: t[2]["a_v_m_s2"]):
        print(f"  k {k:9.3g}  c {c:9.3g}  a_v {r['a_v_m_s2']:.3f}  Nt {r['nt_kn']:.1f}")
    print(
        f"(grid: spring {math.log10(space.variables[0].low):.2f}..."
        f"{math.log10(space.variables[0].high):.2f} log10 N/m, damper log10 N s/m)"
    )
    if args.record:
        keep = ("a_v_m_s2", "nt_kn", "stroke_used", *(f"g_{c}" for c in CONSTRAINTS))
        record(f"passive_sweep_{args.terrain}", {
            "limits": dataclasses.asdict(config.limits),
            "grid": [{"spring_n_per_m": k, "damping_n_s_per_m": c, "violated": v,
                      **{key: r[key] for key in keep}} for k, c, r, v in rows]})  # fmt: skip


if __name__ == "__main__":
    main()
