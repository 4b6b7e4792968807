"""Benchmark: the node graph's real-time factor in lockstep against `xt28 simulate`.

The test track at 0.5 m/s for 30 s (point tyre), recorded to a bag either way: passive with no
controller, and active with the L-EGH controller node in the loop. Each case is run through
`xt28 simulate` (in process) and `xt28 run` (all nodes in one process, EventsExecutor), and the
real-time factor is simulated time over the run's own wall time (set-up and discovery, about a
second, reported apart). Goal (issue 5): graph RTF >= 20 and at least a quarter of simulate's.
Run: `python bench/graph.py` (the ROS domain is private to the benchmark).
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

os.environ.setdefault("ROS_DOMAIN_ID", str(100 + os.getpid() % 100))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

from measured import add_record_option, record  # noqa: E402

from xt28_cli.main import main as xt28  # noqa: E402

DURATION_S = 30.0
CASES = {
    "passive, no controller": ["--suspension", "passive"],
    "active, L-EGH controller": ["--suspension", "active", "--controller", "l_egh"],
}


def timed(command: str, options: list[str], out: Path) -> tuple[float, float]:
    """(the run's own wall time, wall time of the whole command)."""
    start = time.perf_counter()
    args = [command, "--speed", "0.5", "--duration", str(DURATION_S), *options, "--out", str(out)]
    assert xt28([*args, "--no-timeseries"]) == 0
    total = time.perf_counter() - start
    return json.loads((out / "metrics.json").read_text())["wall_time_s"], total


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_record_option(parser)
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    results = {"duration_s": DURATION_S}
    with tempfile.TemporaryDirectory() as tmp:
        for i, (name, options) in enumerate(CASES.items()):
            simulate, _ = timed("simulate", options, Path(tmp) / f"simulate_{i}")
            graph, total = timed("run", options, Path(tmp) / f"run_{i}")
            print(f"{name}: simulate RTF {DURATION_S / simulate:.1f}, graph RTF "
                  f"{DURATION_S / graph:.1f} (ratio {simulate / graph:.2f}; set-up "
                  f"{total - graph:.1f} s)")  # fmt: skip
            results[name] = {"simulate_rtf": DURATION_S / simulate, "graph_rtf": DURATION_S / graph,
                             "ratio": simulate / graph, "set_up_s": total - graph}  # fmt: skip
    if args.record:
        record("graph", results)


if __name__ == "__main__":
    main()
