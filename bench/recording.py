"""Benchmark: the cost of recording a run (its rosbag2 MCAP bag, its time series), one core.

Runs the test track (passive, point tyre, 30 s) without any output, with its bag (messages
encoded and written with zstd while the run goes, as `xt28 simulate` does), and with its time
series kept (`RunConfig.record`), alternately, and reports what each output adds to the run's
time and per message. Goal (issue 13): each at most 25 % of the run without it.
Run: `python bench/recording.py [--repeats 3]`.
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

from xt28_sim.io.bag_reader import read_metadata  # noqa: E402
from xt28_sim.io.run_recorder import RunBagRecorder  # noqa: E402
from xt28_sim.model.params import load_params  # noqa: E402
from xt28_sim.run.runner import RunConfig, Simulator  # noqa: E402
from xt28_sim.terrain.test_track import load_test_track  # noqa: E402

DURATION_S = 30.0


def timed_run(recorder: RunBagRecorder | None, series: bool = False) -> float:
    config = RunConfig(load_params(), load_test_track(), 0.5, DURATION_S, record=series)
    start = time.perf_counter()
    Simulator().run(config, recorder)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    add_record_option(parser)
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    timed_run(None)  # the compiled models loaded, the files read
    plain, recorded, series = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.repeats):
            plain.append(timed_run(None))
            folder = Path(tmp) / f"bag{k}"
            recorded.append(timed_run(RunBagRecorder(folder, {})))
            series.append(timed_run(None, series=True))
        count = read_metadata(folder)["message_count"]
        size = sum(f.stat().st_size for f in folder.iterdir())
    base, bag, kept = min(plain), min(recorded), min(series)
    print(f"run without outputs:   {DURATION_S:g} s in {base:.3f} s, RTF {DURATION_S / base:.0f}")
    print(
        f"run with its bag:      {bag:.3f} s, +{100 * (bag / base - 1):.0f} % (goal <= 25 %); "
        f"{count} messages, {size / 1e6:.1f} MB, {(bag - base) / count * 1e6:.1f} us/message"
    )
    print(f"run with time series:  {kept:.3f} s, +{100 * (kept / base - 1):.0f} % "
          "(goal <= 25 %)")  # fmt: skip
    if args.record:
        record("recording", {
            "duration_s": DURATION_S, "run_s": base, "run_with_bag_s": bag,
            "bag_added": bag / base - 1.0, "series_added": kept / base - 1.0,
            "messages": count, "bag_mb": size / 1e6, "us_per_message": (bag - base) / count * 1e6,
        })  # fmt: skip


if __name__ == "__main__":
    main()
