"""Benchmark: what the CAN bus costs and changes in the node graph (`xt28 run --can virtual`).

The test track at 0.5 m/s for 30 s, lockstep, one process, the L-EGH controller node: semi-active
and active, each run directly and with the controller behind its CAN bridge (python-can's
virtual bus between the simulator's plant adapter and the bridge). Recorded: each metric's
relative difference (the bus's quantisation: xt28.dbc's scalings), the commands through, and
the graph's real-time factor both ways. Run: `python bench/can_bus.py` (the ROS domain is
private to the benchmark).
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

DURATION_S = 30.0
METRICS = ("a_v", "vdv_max_unfactored", "a8", "nt_n")


def run(options: list[str], out: Path) -> dict:
    args = ["run", "--speed", "0.5", "--duration", str(DURATION_S), "--controller", "l_egh",
            *options, "--no-timeseries", "--out", str(out)]  # fmt: skip
    assert xt28(args) == 0
    return json.loads((out / "metrics.json").read_text())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_record_option(parser)
    args = parser.parse_args()
    results = {"duration_s": DURATION_S}
    with tempfile.TemporaryDirectory() as tmp:
        for suspension in ("semi_active", "active"):
            direct = run(["--suspension", suspension], Path(tmp) / f"{suspension}_direct")
            bus = run(["--suspension", suspension, "--can", "virtual"], Path(tmp) / suspension)
            results[suspension] = {
                "difference": {k: bus[k] / direct[k] - 1.0 for k in METRICS},
                "direct": {k: direct[k] for k in METRICS},
                "commands": [direct["commands"]["received"], bus["commands"]["received"]],
                "direct_rtf": DURATION_S / direct["wall_time_s"],
                "can_rtf": DURATION_S / bus["wall_time_s"],
            }
            print(suspension, json.dumps(results[suspension]))
    if args.record:
        record("can_bus", results)


if __name__ == "__main__":
    main()
