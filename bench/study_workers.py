"""Benchmark: evaluations per minute with one and with two local worker processes.

Eight designs of the active L-EGH problem (the corners and the middle of its box, then random
points, fixed seed) on the test track at 0.5 m/s for 30 s, each a recorded run, evaluated
through `make_evaluator` with 1 and with 2 workers. Goal (issue 6): two workers on two cores at
least 1.7 x faster than one. Run: `python bench/study_workers.py`.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402
from measured import add_record_option, record  # noqa: E402

from xt28_opt.evaluators import make_evaluator  # noqa: E402
from xt28_opt.study.design_space import load_design_spaces  # noqa: E402
from xt28_opt.study.evaluation import Task, evaluate  # noqa: E402
from xt28_sim.run.options import RunOptions  # noqa: E402

DESIGNS = 8


def tasks(folder: Path) -> list[Task]:
    space = load_design_spaces()["active_l_egh"]
    low, high = space.bounds()
    points = np.random.default_rng(5).uniform(low, high, (DESIGNS, len(low)))
    options = RunOptions(speed_m_s=0.5, duration_s=30.0, terrain="track")
    out = []
    for x in points:
        task = Task(space, options, tuple(x.tolist()))
        out.append(Task(space, options, task.x, bag=str(folder / task.run_id)))
    return out


def timed(workers: int, folder: Path) -> tuple[float, list[dict]]:
    with make_evaluator(workers) as evaluator:
        evaluator.map(evaluate, tasks(folder / "warm")[:workers], lambda i, r: None)  # start-up
        start = time.perf_counter()
        rows = evaluator.map(evaluate, tasks(folder / "timed"), lambda i, r: None)
        return time.perf_counter() - start, rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_record_option(parser)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        one, rows_one = timed(1, Path(tmp) / "one")
        two, rows_two = timed(2, Path(tmp) / "two")
    same = all(a["a_v_m_s2"] == b["a_v_m_s2"] for a, b in zip(rows_one, rows_two, strict=True))
    print(
        f"{DESIGNS} recorded 30 s runs: 1 worker {one:.1f} s, 2 workers {two:.1f} s, "
        f"speed-up {one / two:.2f} (goal >= 1.7); results identical: {same}"
    )
    if args.record:
        record("study_workers", {"designs": DESIGNS, "one_worker_s": one, "two_workers_s": two,
                                 "speed_up": one / two, "identical": same})  # fmt: skip


if __name__ == "__main__":
    main()
