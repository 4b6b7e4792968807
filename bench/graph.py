"""Benchmark: the node graph's real-time factor in lockstep against `xt28 simulate`.

The test track at 0.5 m/s for 30 s (point tyre), recorded to a bag either way: passive with no
controller, and active with the L-EGH controller node in the loop. Each case is run through
`xt28 simulate` (in process) and `xt28 run` (all nodes in one process, EventsExecutor), and the
real-time factor is simulated time over the run's own wall time (set-up and discovery, about a
second, reported apart). Goals: issue 5, graph RTF >= 20 and at least a quarter of simulate's;
issue 26, RTF >= 10 passive and >= 5 with the controller node.
Then the real-time mode (`--mode realtime`, 10 s, active L-EGH), the controller node on its
timer and on each sample (`--trigger sensors`), three runs each: the share of control steps
whose command came late or never, i.e. not before the next step's readings (issue 26's goal:
under 1 %). The lockstep cases run on one
core, the real-time ones on both.
Run: `python bench/graph.py` (the ROS domain is private to the benchmark).
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np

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
REALTIME_S = 10.0
REALTIME = ["--mode", "realtime", *CASES["active, L-EGH controller"]]
TRIGGERS = ("timer", "sensors")
REALTIME_REPEATS = 3
"""Real-time runs per trigger (the machine is noisy: each run's figures, and their median)."""


def timed(command: str, options: list[str], out: Path,
          duration_s: float = DURATION_S) -> tuple[dict, float]:  # fmt: skip
    """(the run's metrics.json, wall time of the whole command)."""
    start = time.perf_counter()
    args = [command, "--speed", "0.5", "--duration", str(duration_s), *options, "--out", str(out)]
    assert xt28([*args, "--no-timeseries"]) == 0
    total = time.perf_counter() - start
    return json.loads((out / "metrics.json").read_text()), total


def realtime(out: Path, trigger: str) -> dict:
    """The real-time graph's command counts (metrics.json's `commands`) and its late share: the
    steps whose command did not come in before the next step's readings went out (`missing`;
    an answer that came after them is `late` as well, so the two are not added)."""
    metrics, _ = timed("run", [*REALTIME, "--trigger", trigger], out, REALTIME_S)
    commands = metrics["commands"]
    counts = {k: commands[k] for k in ("answered_steps", "received", "on_time", "late", "missing")}
    late = commands["missing"] / commands["answered_steps"]
    return {"status": metrics["status"], "late_fraction": late, **counts}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_record_option(parser)
    args = parser.parse_args()
    cores = os.sched_getaffinity(0) if hasattr(os, "sched_setaffinity") else None
    if cores:
        os.sched_setaffinity(0, {min(cores)})
    results = {"duration_s": DURATION_S}
    with tempfile.TemporaryDirectory() as tmp:
        for i, (name, options) in enumerate(CASES.items()):
            simulate, _ = timed("simulate", options, Path(tmp) / f"simulate_{i}")
            graph, total = timed("run", options, Path(tmp) / f"run_{i}")
            simulate_s, graph_s = simulate["wall_time_s"], graph["wall_time_s"]
            print(f"{name}: simulate RTF {DURATION_S / simulate_s:.1f}, graph RTF "
                  f"{DURATION_S / graph_s:.1f} (ratio {simulate_s / graph_s:.2f}; set-up "
                  f"{total - graph_s:.1f} s)")  # fmt: skip
            results[name] = {"simulate_rtf": DURATION_S / simulate_s,
                             "graph_rtf": DURATION_S / graph_s, "ratio": simulate_s / graph_s,
                             "set_up_s": total - graph_s}  # fmt: skip
        if cores:
            os.sched_setaffinity(0, cores)
        results["realtime_s"] = REALTIME_S
        for trigger in TRIGGERS:
            runs = [realtime(Path(tmp) / f"realtime_{trigger}_{i}", trigger)
                    for i in range(REALTIME_REPEATS)]  # fmt: skip
            shares = [run["late_fraction"] for run in runs]
            results[f"realtime, controller on the {trigger}"] = {
                "runs": runs,
                "median_late_fraction": float(np.median(shares)),
            }
            print(f"real time, controller on the {trigger}: steps answered late "
                  + ", ".join(f"{100 * f:.2f} %" for f in shares)
                  + f" of {runs[0]['answered_steps']} steps")  # fmt: skip
    if args.record:
        record("graph", results)


if __name__ == "__main__":
    main()
