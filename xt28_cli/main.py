"""`xt28 <subcommand> ...`: dispatch to the tools of the xt28 packages."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from typing import NoReturn

from xt28_cli import graph as graph_cli
from xt28_cli import replay as replay_cli
from xt28_cli import rerun as rerun_cli
from xt28_cli import simulate as simulate_cli
from xt28_cli import study as study_cli
from xt28_metrics import cli as metrics_cli
from xt28_metrics.errors import InputError
from xt28_sim import summary_cli, terrain_cli

SUBCOMMANDS = {
    "metrics": (metrics_cli, "ISO 2631-1 / Directive 2002/44/EC report of a CSV signal"),
    "terrain": (terrain_cli, "write an ISO 8608 terrain or the test track as a profile CSV"),
    "simulate": (simulate_cli, "one run of the XT28 over a terrain: metrics.json, timeseries.npz"),
    "run": (graph_cli, "one run in the ROS 2 node graph (lockstep or real time): as simulate"),
    "summary": (summary_cli, "a table of runs' metrics (xt28 simulate output folders)"),
    "replay": (replay_cli, "publish a recorded run's bag, or re-check its controller"),
    "study": (study_cli, "the paper's study: NSGA-II fronts, verification, Table 1, report"),
    "rerun": (rerun_cli, "run one evaluation of a study again from its table row"),
}


class OneLineErrorParser(argparse.ArgumentParser):
    """Usage errors as one line and exit status 2, like every other input error."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineErrorParser(prog="xt28", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineErrorParser)
    for name, (module, summary) in SUBCOMMANDS.items():
        module.add_arguments(sub.add_parser(name, help=summary, description=module.__doc__))
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run a subcommand; bad input is one line on stderr and exit status 2, never a traceback."""
    args = build_parser().parse_args(argv)
    module, _ = SUBCOMMANDS[args.command]
    try:
        return module.run(args)
    except InputError as exc:
        print(f"xt28 {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
