"""`xt28 replay BAG [--rate R] [--foxglove [PORT]] [--check-controller]`: publish a recorded run
(on ROS 2, or to Foxglove with `--foxglove`), or re-check its controller: a fresh controller fed
the recorded inputs must give the recorded commands.

Any rosbag2 bag (MCAP or sqlite3; xt28's, `ros2 bag record`'s, converted ones). What a bag from
another tool does not record (the controller, the suspension, the machine) comes from the
options below, or the defaults, with a warning naming each.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from xt28_cli.simulate import FOXGLOVE_PORT
from xt28_common import json_file
from xt28_sim.model.suspension_kinds import COMMANDED


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("bag", type=Path, metavar="BAG", help="a bag folder, .mcap or .db3 file")
    parser.add_argument(
        "--rate", type=float, default=1.0,
        help="speed against recorded time, > 0 (default 1; a fast replay is a large rate)",
    )  # fmt: skip
    parser.add_argument(
        "--foxglove", type=int, nargs="?", const=FOXGLOVE_PORT, metavar="PORT",
        help="serve the bag to Foxglove instead of ROS (a WebSocket server on 127.0.0.1:PORT, "
        f"default {FOXGLOVE_PORT}; /tf included), at its rate once a client connects",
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
    from xt28_sim.io.bag_reader import check_rate

    check_rate(args.rate)
    if args.foxglove is not None:
        from xt28_sim.io.foxglove_view import serve_bag

        count = serve_bag(args.bag, args.foxglove, args.rate, _waiting, _warn)
        print(f"served {count} messages from {args.bag} to Foxglove", file=sys.stderr)
        return 0
    from xt28_sim.ros.bag_player import replay_bag  # ROS: imported only to publish

    count = replay_bag(args.bag, args.rate, warn=_warn)
    print(f"replayed {count} messages from {args.bag}", file=sys.stderr)
    return 0


def _waiting(url: str) -> None:
    print(
        f"xt28 replay: Foxglove server on {url}: open it in Foxglove (layout "
        "foxglove/xt28.json); the replay starts when it connects",
        file=sys.stderr,
        flush=True,
    )
