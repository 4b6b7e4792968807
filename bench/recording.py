"""Benchmark: the cost of recording a run to a rosbag2 MCAP bag, per message, one core.

Runs the test track (passive, point tyre, 30 s) with and without its bag (messages encoded and
written with zstd while the run goes, as `xt28 simulate` does) and reports the cost per message
and both real-time factors. Goal (issue 5): at most 10 µs per message and a recorded run at
least 40 x real time. Run: `python bench/recording.py`.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

from xt28_sim.io.bag_reader import read_metadata  # noqa: E402
from xt28_sim.io.run_recorder import RunBagRecorder  # noqa: E402
from xt28_sim.model.params import load_params  # noqa: E402
from xt28_sim.run.runner import RunConfig, Simulator  # noqa: E402
from xt28_sim.terrain.test_track import load_test_track  # noqa: E402

DURATION_S = 30.0


def timed_run(recorder: RunBagRecorder | None) -> float:
    config = RunConfig(load_params(), load_test_track(), 0.5, DURATION_S)
    start = time.perf_counter()
    Simulator().run(config, recorder)
    return time.perf_counter() - start


def main() -> None:
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    plain = min(timed_run(None) for _ in range(2))
    with tempfile.TemporaryDirectory() as tmp:
        recorded = []
        for k in range(2):
            folder = Path(tmp) / f"bag{k}"
            recorded.append(timed_run(RunBagRecorder(folder, {})))
        count = read_metadata(folder)["message_count"]
        size = sum(f.stat().st_size for f in folder.iterdir())
    recorded_s = min(recorded)
    per_message = (recorded_s - plain) / count
    print(f"run without a bag: {DURATION_S:g} s in {plain:.2f} s, RTF {DURATION_S / plain:.1f}")
    print(f"run with its bag:  {DURATION_S:g} s in {recorded_s:.2f} s, "
          f"RTF {DURATION_S / recorded_s:.1f} (goal >= 40)")  # fmt: skip
    print(f"bag: {count} messages, {size / 1e6:.1f} MB; recording "
          f"{per_message * 1e6:.1f} us/message (goal <= 10)")  # fmt: skip


if __name__ == "__main__":
    main()
