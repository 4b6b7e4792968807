"""Benchmark: the cost of recording a run to a rosbag2 MCAP bag, per message, one core.

Simulates the test track (passive, point tyre, 30 s), then times writing its bag (message
encoding, MCAP with zstd) and reports µs per message and the
real-time factor of the run with and without recording. Goal (issue 5): at most 10 µs per
message and a recorded run at least 40 x real time. Run: `python bench/recording.py`.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

from xt28_sim.params import load_params  # noqa: E402
from xt28_sim.rosbag import read_metadata  # noqa: E402
from xt28_sim.run_bag import write_run_bag  # noqa: E402
from xt28_sim.runner import RunConfig, Simulator  # noqa: E402
from xt28_sim.test_track import load_test_track  # noqa: E402


def main() -> None:
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    params = load_params()
    result = Simulator().run(RunConfig(params, load_test_track(), 0.5, 30.0, record=True))
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        bag = write_run_bag(Path(tmp) / "bag", result.timeseries, params.numerics.control_steps,
                            result.static_wheel_load_n, {}, result.status, "passive")  # fmt: skip
        elapsed = time.perf_counter() - start
        count = read_metadata(bag)["message_count"]
        size = sum(f.stat().st_size for f in bag.iterdir())
    print(f"run: {result.sim_time_s:g} s simulated in {result.wall_time_s:.2f} s "
          f"(RTF {result.sim_time_s / result.wall_time_s:.1f}, time series recorded)")  # fmt: skip
    print(f"bag: {count} messages in {elapsed:.2f} s = {elapsed / count * 1e6:.1f} us/message, "
          f"{size / 1e6:.1f} MB")  # fmt: skip
    total = result.wall_time_s + elapsed
    print(f"recorded run: RTF {result.sim_time_s / total:.1f} (goal >= 40)")


if __name__ == "__main__":
    main()
