"""Benchmark: a calibration from a bag, with one and with two local worker processes.

The recovery case of `test/integration/test_calibration.py`: a bag of the test track at 1 m/s
for 14 s (passive, point tyre) with three parameters perturbed 15-19 %, calibrated from the
shipped values with `xt28 calibrate`'s core. Reports the runs, the wall time, the runs per second
and the largest error against the true values, for 1 and 2 workers (two workers also run each
trial's Jacobian with it; the result is the same to the bit). Run: `python bench/calibration.py`.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

from measured import add_record_option, record  # noqa: E402

from xt28_cli.main import main  # noqa: E402
from xt28_opt.calibration.fit import calibrate  # noqa: E402
from xt28_opt.calibration.parameters import fit_parameters  # noqa: E402
from xt28_opt.calibration.sources import bag_problem  # noqa: E402
from xt28_opt.evaluators import make_evaluator  # noqa: E402
from xt28_sim.model.params import load_params  # noqa: E402

TRUE = {
    "tire.vertical_stiffness_n_per_m": (9.2e5, 6e5, 1.2e6),
    "suspension.damping_n_s_per_m": (9.5e4, 5e4, 1.5e5),
    "suspension.spring_stiffness_n_per_m": (1.15e6, 7e5, 1.5e6),
}
"""Path: (true value, lower bound, upper bound)."""


def main_bench() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_record_option(parser)
    args = parser.parse_args()
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "truth"
        sets = [w for key, (value, _, _) in TRUE.items() for w in ("--set", f"{key}={value}")]
        assert main(["simulate", "--speed", "1", "--duration", "14", *sets, "--no-timeseries",
                     "--out", str(out)]) == 0  # fmt: skip
        machine = {"params_file": "", "overrides": []}
        problem, options = bag_problem(out / "bag", {}, machine, ("seat", "chassis_rate",
                                       "arm_angle", "wheel_load"), 0.05, [])  # fmt: skip
        params = load_params()
        specs = [(key, low, high) for key, (_, low, high) in TRUE.items()]
        parameters = fit_parameters(specs, params, options)
        paths = [p.path for p in parameters]
        found = {}
        for workers in (1, 2):
            with make_evaluator(workers) as evaluator:
                calibrate(problem, parameters, params, evaluator)  # warm: kernels, workers
                started = time.perf_counter()
                result = calibrate(problem, parameters, params, evaluator)
                wall = time.perf_counter() - started
            error = max(abs(v / TRUE[p.path][0] - 1.0)
                        for p, v in zip(parameters, result.values, strict=True))  # fmt: skip
            found[workers] = result.values
            rate = result.runs / wall
            print(f"{workers} worker(s): {result.runs} runs in {wall:.1f} s, {rate:.2f} runs/s; "
                  f"largest error {100 * error:.3f} %")  # fmt: skip
            results[f"{workers}_workers"] = {"runs": result.runs, "wall_s": wall,
                                             "largest_error": error,
                                             "cost_start": 0.5 * sum(r * r for r in
                                                                     result.start_residuals),
                                             "cost": result.cost,
                                             "values": dict(zip(paths, result.values,
                                                                strict=True))}  # fmt: skip
        print(f"same result with 1 and 2 workers: {found[1] == found[2]}")
    results["identical"] = found[1] == found[2]
    results["speed_up"] = results["1_workers"]["wall_s"] / results["2_workers"]["wall_s"]
    if args.record:
        record("calibration", results)


if __name__ == "__main__":
    main_bench()
