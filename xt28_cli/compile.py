"""`xt28 compile`: compile the kernels a first run and the quick study need, once per machine.

numba compiles each per-step kernel on its first use on a machine and caches it on disk
(`xt28_sim.model.compiled`: a folder per state of the kernels' sources); a process that finds
it cached loads it in milliseconds. This command makes one short recorded run of each kind of
run the quick study makes (`Study.kernel_jobs`: the baselines and the five problems, on the
point and the enveloping tyre; the README's first runs are among them) and of each commanded
suspension without a controller in the loop (what the node graph's simulator steps), each kind
once on one of N worker processes, then marks the cache: a second call returns at once. `make`
runs it after building the pybullet bridge, so `make demo` and `make test` start compiled.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import tempfile
import time
from pathlib import Path

from xt28_opt.evaluators import make_evaluator
from xt28_opt.study.config import preset
from xt28_opt.study.design_space import DesignSpace
from xt28_opt.study.study import Study, VerifyJob, verify_design
from xt28_sim.model.commands import COMMANDED
from xt28_sim.model.compiled import kernel_cache_dir

MARK = "compiled.json"
"""In the cache folder: what `xt28 compile` compiled there."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--workers", type=int, default=2, metavar="N", help="local processes")
    parser.add_argument("--force", action="store_true", help="compile even if marked done")


def jobs(folder: Path) -> list[VerifyJob]:
    """The runs that compile what `xt28 compile` promises (see the module docstring)."""
    study = Study(preset("quick"), folder / "study")
    found = study.kernel_jobs(folder / "runs")
    passive = next(j for j in found if j.task.space.name == "passive")
    for suspension in COMMANDED:  # the graph's simulator: commands held, no controller in it
        held = DesignSpace(f"{suspension}_held", suspension, "none", ())
        task = dataclasses.replace(passive.task, space=held, x=())
        found.append(VerifyJob(task, str(folder / "runs" / held.name)))
    return found


def run(args: argparse.Namespace) -> int:
    cache = kernel_cache_dir()
    mark = cache / MARK
    if mark.is_file() and not args.force:
        print(f"xt28 compile: the kernels are compiled already ({cache})", file=sys.stderr)
        return 0
    started = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="xt28-compile-") as tmp:
        todo = jobs(Path(tmp))
        print(f"xt28 compile: {len(todo)} short runs on {args.workers} workers, compiling what "
              f"the first runs and the quick study need (once per machine)",
              file=sys.stderr)  # fmt: skip
        with make_evaluator(args.workers, None) as evaluator:
            done = evaluator.map(verify_design, todo, lambda i, r: None)
    kinds = [f"{j.task.space.name} on the {j.task.options.tire} tyre" for j in todo]
    failed = [f"{k}: {status}" for k, (_, status) in zip(kinds, done, strict=True)
              if status != "finished" and not status.startswith("violates")]  # fmt: skip
    if failed:  # the kernels compiled all the same: a run that ends early has stepped
        print(f"xt28 compile: note: {'; '.join(failed)}", file=sys.stderr)
    cache.mkdir(parents=True, exist_ok=True)
    mark.write_text(json.dumps({"runs": kinds}, indent=2) + "\n")
    took = time.monotonic() - started
    print(f"xt28 compile: done in {took:.0f} s; cached in {cache}", file=sys.stderr)
    return 0
