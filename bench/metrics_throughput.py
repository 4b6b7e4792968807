"""Benchmark: streaming ISO 2631-1 metrics throughput on 3-axis seat data, one core.

Reports 3-axis samples per second (one sample = one x, y, z triple) for several chunk sizes, and
the ratio to a bare weighting-filter pass over the same data (the floor any implementation pays).
Goal: at least 2 million 3-axis samples per second. Run: `make bench` or
`python bench/metrics_throughput.py [--seconds 600] [--fs 1000]`.
"""

from __future__ import annotations

import argparse
import os
import time

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402
from measured import add_record_option, record  # noqa: E402

from xt28_metrics import WeightingFilter, WholeBodyVibration, seat_axes  # noqa: E402


def best_of(repeats: int, fn) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=600.0, help="signal length (s)")
    parser.add_argument("--fs", type=float, default=1000.0, help="sampling rate (Hz)")
    parser.add_argument("--repeats", type=int, default=3)
    add_record_option(parser)
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    n = round(args.seconds * args.fs)
    x = np.random.default_rng(0).standard_normal((n, 3))
    axes = seat_axes(["ax", "ay", "az"])

    def bare_filters():
        for column, axis in enumerate(axes):
            WeightingFilter(axis.weighting, args.fs).process(x[:, column])

    floor = best_of(args.repeats, bare_filters)
    print(f"{n} 3-axis samples at {args.fs:g} Hz ({args.seconds:g} s of signal), one core")
    print(f"bare weighting filters: {n / floor / 1e6:6.2f} M samples/s")
    results = {"seconds": args.seconds, "fs_hz": args.fs, "samples": n,
               "bare_m_samples_per_s": n / floor / 1e6, "chunks": {}}  # fmt: skip
    for chunk in (100, 1000, 10_000, n):

        def stream(chunk=chunk):
            seat = WholeBodyVibration(axes, args.fs)
            for start in range(0, n, chunk):
                seat.update(x[start : start + chunk])
            seat.result()

        elapsed = best_of(args.repeats, stream)
        print(
            f"streaming metrics, chunk {chunk:>7}: {n / elapsed / 1e6:6.2f} M samples/s "
            f"({elapsed / floor:4.2f} x the bare filters, "
            f"{args.seconds / elapsed:8.0f} x real time)"
        )
        results["chunks"]["whole" if chunk == n else str(chunk)] = {
            "m_samples_per_s": n / elapsed / 1e6, "vs_bare": elapsed / floor}  # fmt: skip
    if args.record:
        record("metrics_throughput", results)


if __name__ == "__main__":
    main()
