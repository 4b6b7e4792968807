"""`xt28 replay BAG [--rate R] [--check-controller]`: publish a recorded run, or re-check its
controller: a fresh controller fed the recorded inputs must give the recorded commands.

Any rosbag2 bag (MCAP or sqlite3; xt28's, `ros2 bag record`'s, converted ones). What a bag from
another tool does not record (the controller, the suspension, the machine) comes from the
options below, or the defaults, with a warning naming each.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from xt28_common import json_file
from xt28_sim.model.suspension_kinds import COMMANDED


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("bag", type=Path, metavar="BAG", help="a bag folder, .mcap or .db3 file")
    parser.add_argument(
        "--rate", type=float, default=1.0,
        help="speed against recorded time, > 0 (default 1; a fast replay is a large rate)",
    )  # fmt: skip
    parser.add_argument(
        "--check-controller",
        action="store_true",
        help="compare a fresh controller's commands with the recorded ones (exit 1 if they differ)",
    )
    check = parser.add_argument_group("for --check-controller, where the bag does not say")
    check.add_argument("--controller", help="the controller strategy (egh, l_egh, ...)")
    check.add_argument("--suspension", choices=COMMANDED)
    check.add_argument("--params", type=Path, metavar="FILE.yaml", help="machine parameter file")
    check.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                       help="override a machine parameter")  # fmt: skip


def _warn(text: str) -> None:
    print(f"xt28 replay: warning: {text}", file=sys.stderr)


def run(args: argparse.Namespace) -> int:
    if args.check_controller:
        from xt28_control.regression import check_controller

        given = {"controller": args.controller, "suspension": args.suspension,
                 "params_file": str(args.params) if args.params else "",
                 "overrides": list(args.set)}  # fmt: skip
        result = check_controller(args.bag, run={k: v for k, v in given.items() if v},
                                  warn=_warn)  # fmt: skip
        sys.stdout.write(json_file.dumps(result, indent=2) + "\n")
        return 0 if result["reproduced"] else 1
    from xt28_sim.ros.bag_player import check_rate, replay_bag  # ROS: imported only to publish

    check_rate(args.rate)
    count = replay_bag(args.bag, args.rate, warn=_warn)
    print(f"replayed {count} messages from {args.bag}", file=sys.stderr)
    return 0
