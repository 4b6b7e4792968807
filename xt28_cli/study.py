"""`xt28 study`: the paper's study (optimise, verify, compare, report); `--quick` by default.

Writes into DIR (default bags/study_<preset>): study.json, study.csv (every evaluation),
table1.json, checkpoints/, bags/ (every evaluation's run, within --bag-budget), verify/ and
report/ (report.html, fronts, Table 1, plots). `--resume` continues a killed study.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

from xt28_opt.calibration.report import calibrated_options
from xt28_opt.evaluators import make_evaluator
from xt28_opt.progress_bar import ProgressBar
from xt28_opt.study.config import StudyConfig, preset
from xt28_opt.study.kernels import compile_study
from xt28_opt.study.report import table1_markdown, write_report
from xt28_opt.study.study import Study, table1


def add_arguments(parser: argparse.ArgumentParser) -> None:
    which = parser.add_mutually_exclusive_group()
    which.add_argument("--quick", action="store_true", help="the demo budget (default)")
    which.add_argument("--full", action="store_true", help="the paper-scale budget")
    which.add_argument("--config", type=Path, metavar="FILE.yaml", help="a study config")
    parser.add_argument("--out", type=Path, metavar="DIR", help="default: bags/study_<name>")
    parser.add_argument("--workers", type=int, default=2, metavar="N", help="local processes")
    parser.add_argument("--dask", metavar="tcp://HOST:PORT", help="a Dask scheduler instead")
    parser.add_argument("--resume", action="store_true", help="continue a killed study")
    parser.add_argument("--bag-budget", type=float, metavar="GB", help="disk for the bags")
    parser.add_argument("--seed", type=int, help="NSGA-II seed (default: the config's)")
    parser.add_argument(
        "--calibration",
        type=Path,
        metavar="DIR",
        help="study the model an xt28 calibrate run made (its DIR): its params.yaml on every "
        "terrain, its fitted terrain numbers where a terrain reads them",
    )


def config_of(args: argparse.Namespace) -> StudyConfig:
    config = (
        StudyConfig.from_yaml(args.config)
        if args.config
        else preset("full" if args.full else "quick")
    )
    if args.seed is not None:
        config = dataclasses.replace(config, nsga=dataclasses.replace(config.nsga, seed=args.seed))
    if args.bag_budget is not None:
        config = dataclasses.replace(config, bag_budget_gb=args.bag_budget)
    if args.calibration is not None:
        terrains = {n: calibrated_options(o, args.calibration) for n, o in config.terrains.items()}
        config = dataclasses.replace(config, name=f"{config.name}_calibrated", terrains=terrains)
    return config.validated()


def run(args: argparse.Namespace) -> int:
    config = config_of(args)
    out = args.out or Path("bags") / f"study_{config.name}"
    bar = ProgressBar()
    started = time.monotonic()
    study = Study(config, out, progress=bar, note=bar.note)
    with make_evaluator(args.workers, args.dask, note=bar.note) as evaluator:
        if not args.dask:  # a cluster's workers keep caches of their own
            compile_study(study, evaluator)
        result = study.run(evaluator, resume=args.resume)
    report = write_report(result)
    minutes = (time.monotonic() - started) / 60.0
    print(table1_markdown(table1(result)))
    print(
        f"study {config.name}: {minutes:.1f} min; report {report / 'report.html'}", file=sys.stderr
    )
    return 0
