"""`xt28 <subcommand> ...`: dispatch to the tools of the xt28 packages."""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence
from importlib import metadata
from typing import NoReturn

from xt28_common.errors import InputError
from xt28_common.interrupts import exit_status, raise_on_stop_signals

SUBCOMMANDS = {  # name: (module with add_arguments and run, summary)
    "metrics": ("xt28_cli.metrics", "ISO 2631-1 / Directive 2002/44/EC report of a CSV signal"),
    "terrain": ("xt28_cli.terrain", "write an ISO 8608 terrain or the test track as a CSV"),
    "simulate": ("xt28_cli.simulate", "one run of the XT28 over a terrain: metrics.json, bag"),
    "run": ("xt28_cli.run", "one run in the ROS 2 node graph (lockstep or real time)"),
    "summary": ("xt28_cli.summary", "a table of runs' metrics (xt28 simulate folders)"),
    "replay": ("xt28_cli.replay", "publish a recorded run's bag, or re-check its controller"),
    "study": ("xt28_cli.study", "the paper's study: NSGA-II fronts, verification, Table 1"),
    "rerun": ("xt28_cli.rerun", "run one evaluation of a study again from its table row"),
    "sweep": ("xt28_cli.sweep", "each system against forward speed: the highest compliant one"),
    "calibrate": ("xt28_cli.calibrate", "fit the model's parameters to targets or to a bag"),
    "compile": ("xt28_cli.compile", "compile the kernels of the first runs and the quick study"),
    "urdf": ("xt28_cli.urdf", "the machine's robot model (URDF) from its parameter file"),
    "timing": (
        "xt28_cli.timing",
        "the controller node's real-time loop, timed as ros2_control does",
    ),
}
"""A subcommand's module is imported only when it is the one asked for: `xt28 --help` loads
none of them (nor scipy, pybullet or rclpy)."""


class OneLineErrorParser(argparse.ArgumentParser):
    """Usage errors as one line and exit status 2, like every other input error."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _version() -> str:
    try:
        return metadata.version("xt28")
    except metadata.PackageNotFoundError:
        return "unknown (not installed)"


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser; only `command`'s own arguments are loaded (its module imported)."""
    parser = OneLineErrorParser(prog="xt28", description=__doc__)
    parser.add_argument("--version", action="version", version=f"xt28 {_version()}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineErrorParser)
    for name, (module_name, summary) in SUBCOMMANDS.items():
        if name == command:
            module = importlib.import_module(module_name)
            module.add_arguments(sub.add_parser(name, help=summary, description=module.__doc__))
        else:
            sub.add_parser(name, help=summary, add_help=False)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run a subcommand; bad input is one line on stderr and exit status 2, never a traceback;
    SIGINT or SIGTERM stop it with its outputs closed and marked, exit status 128 + signal."""
    words = list(sys.argv[1:] if argv is None else argv)
    command = next((w for w in words if not w.startswith("-")), None)
    args = build_parser(command if command in SUBCOMMANDS else None).parse_args(words)
    module = importlib.import_module(SUBCOMMANDS[args.command][0])
    if argv is None:  # the console script (tests call main() in their own process)
        raise_on_stop_signals()
    try:
        return module.run(args)
    except InputError as exc:
        print(f"xt28 {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # a full disk, a folder that cannot be written: a fact, not a bug
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"xt28 {args.command}: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        print(f"xt28 {args.command}: interrupted ({exc or 'SIGINT'}); what was written is "
              f"closed and marked interrupted", file=sys.stderr)  # fmt: skip
        return exit_status(exc)


if __name__ == "__main__":
    sys.exit(main())
