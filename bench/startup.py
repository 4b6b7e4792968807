"""Benchmark: a run's start-up in a fresh process: imports, plant build, the compiled loop loaded.

Each repeat starts a new Python process that imports the runner, builds the plant (test track,
passive, point tyre) and takes its first physics step (which loads the compiled loop from the
on-disk cache, or compiles it on a machine's first use), timing each with perf_counter. Goal
(issue 13): under 2 s in all with a warm cache. Run: `python bench/startup.py [--repeats 3]`.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

from measured import add_record_option, record

CHILD = """
import json, time
t0 = time.perf_counter()
import numpy as np
from xt28_sim.model.params import load_params
from xt28_sim.physics.plant import XT28Plant
from xt28_sim.run.runner import RunConfig, Simulator
from xt28_sim.terrain.test_track import load_test_track
t1 = time.perf_counter()
plant = XT28Plant(load_params(), load_test_track(), "passive", "point", 0.5, 3.0)
t2 = time.perf_counter()
plant.step(np.full(6, np.nan))
t3 = time.perf_counter()
plant.close()
print(json.dumps({"imports": t1 - t0, "build": t2 - t1, "first step": t3 - t2}))
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    add_record_option(parser)
    args = parser.parse_args()
    runs = []
    for _ in range(args.repeats):
        out = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True,
                             check=True).stdout  # fmt: skip
        t = json.loads(out.strip().splitlines()[-1])
        print(f"imports {t['imports']:.2f} s, plant build {t['build']:.2f} s, first step (the "
              f"compiled loop loaded) {t['first step']:.2f} s: {sum(t.values()):.2f} s "
              "(goal < 2 s warm)")  # fmt: skip
        runs.append(t | {"total": sum(t.values())})
    if args.record:
        record("startup", {key: {"min": min(r[key] for r in runs), "max": max(r[key] for r in runs)}
                           for key in runs[0]})  # fmt: skip


if __name__ == "__main__":
    main()
