"""Benchmark: the controller node's real-time loop (`xt28 timing`) in each way it can run here.

Semi-active L-EGH at 250 Hz, 30 s of steady commanding per case: updates started by each sensor
sample as it arrives (the node's lockstep mode) or by the node's own timer; rclpy's
SingleThreadedExecutor or its EventsExecutor; the process on any CPU, pinned to one (the rig on
the other), and pinned with SCHED_FIFO priority 80. Each case's timing.json goes to the record
(docs/hil.md quotes them). Run on a quiet machine: `python bench/timing.py` (the ROS domain is
private to the benchmark; `--duration S` for shorter cases).
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
from pathlib import Path

os.environ.setdefault("ROS_DOMAIN_ID", str(100 + os.getpid() % 100))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")

from measured import add_record_option, record

from xt28_cli.main import main as xt28

CASES = {
    "sensors": [],
    "timer": ["--trigger", "timer"],
    "sensors, events executor": ["--executor", "events"],
    "sensors, pinned": ["--cpu", "1"],
    "sensors, pinned, SCHED_FIFO 80": ["--cpu", "1", "--fifo-priority", "80"],
    "timer, pinned, SCHED_FIFO 80": ["--trigger", "timer", "--cpu", "1", "--fifo-priority", "80"],
}
KEPT = ("updates", "period_mean_s", "period_std_s", "period_max_s", "rate_mean_error_hz",
        "rate_std_hz", "execution_mean_s", "execution_std_s", "execution_p99_s",
        "execution_p999_s", "execution_max_s", "decision_mean_s", "overruns",
        "sensor_age_mean_s", "sensor_age_max_s", "late_fraction", "answers",
        "source_period_std_s", "watchdog_s", "watchdog_reaction_s", "watchdog_reactions_s",
        "watchdog_reaction_limit_s", "verdicts", "goals", "machine")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=30.0, metavar="S")
    add_record_option(parser)
    args = parser.parse_args()
    results = {"duration_s": args.duration}
    with tempfile.TemporaryDirectory() as tmp:
        for i, (name, options) in enumerate(CASES.items()):
            out = Path(tmp) / str(i)
            assert xt28(["timing", "--duration", str(args.duration), *options,
                         "--out", str(out)]) == 0  # fmt: skip
            report = json.loads((out / "timing.json").read_text())
            results[name] = {"options": " ".join(options)} | {k: report[k] for k in KEPT}
    if args.record:
        record("timing", results)


if __name__ == "__main__":
    main()
