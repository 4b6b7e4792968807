"""`xt28 replay BAG [--rate R] [--check-controller]`: publish a recorded run, or re-check its
controller: a fresh controller fed the recorded inputs must give the recorded commands."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from xt28_metrics import json_output


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("bag", type=Path, metavar="BAG", help="a run's bag folder or .mcap file")
    parser.add_argument(
        "--rate", type=float, default=1.0, help="speed against recorded time (<= 0: unpaced)"
    )
    parser.add_argument(
        "--check-controller",
        action="store_true",
        help="compare a fresh controller's commands with the recorded ones (exit 1 if they differ)",
    )


def run(args: argparse.Namespace) -> int:
    if args.check_controller:
        from xt28_control.regression import check_controller

        result = check_controller(args.bag)
        sys.stdout.write(json_output.dumps(result, indent=2) + "\n")
        return 0 if result["reproduced"] else 1
    from xt28_sim.replay_node import replay_bag  # ROS: imported only to publish

    count = replay_bag(args.bag, args.rate)
    print(f"replayed {count} messages from {args.bag}", file=sys.stderr)
    return 0
