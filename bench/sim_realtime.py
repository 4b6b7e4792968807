"""Benchmark: real-time factor of the simulator runner against bare pybullet stepping, one core.

For the point and the enveloping tyre (passive suspension, default physics step, the test track
at 0.5 m/s for 30 s) it reports the runner's real-time factor (simulated seconds per wall
second, plant build included) and, for the same multibody at the same step, that of a bare
`stepSimulation` loop with no forces; their ratio is the runner's overhead. Goals (issue 3):
RTF >= 100 (point), >= 30 (enveloping), overhead at most half the bare stepping time.
Run: `make bench` or `python bench/sim_realtime.py [--repeats 3]`.
"""

from __future__ import annotations

import argparse
import os
import time

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

from xt28_sim.model.params import load_params  # noqa: E402
from xt28_sim.physics.bullet import pybullet  # noqa: E402
from xt28_sim.physics.plant import XT28Plant  # noqa: E402
from xt28_sim.run.runner import RunConfig, Simulator  # noqa: E402
from xt28_sim.terrain.test_track import load_test_track  # noqa: E402

DURATION_S = 30.0


def bare_step_seconds(params, terrain, steps: int = 20_000) -> float:
    """Wall time of one bare stepSimulation of the same multibody."""
    plant = XT28Plant(params, terrain, "passive", "point", 0.5, 3.0)
    try:
        start = time.perf_counter()
        for _ in range(steps):
            pybullet.stepSimulation(physicsClientId=plant.client)
        return (time.perf_counter() - start) / steps
    finally:
        plant.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    params = load_params()
    terrain = load_test_track()
    dt = params.numerics.physics_step_s
    bare = min(bare_step_seconds(params, terrain) for _ in range(args.repeats))
    print(f"physics step {dt * 1e3:g} ms; bare stepSimulation {bare * 1e6:.1f} us/step, "
          f"RTF {dt / bare:.0f}")  # fmt: skip
    for tire, goal in (("point", 100), ("enveloping", 30)):
        config = RunConfig(params, terrain, 0.5, DURATION_S, "passive", tire)
        wall = min(Simulator().run(config).wall_time_s for _ in range(args.repeats))
        per_step = wall / (DURATION_S / dt)
        print(
            f"runner, {tire:10s} tyre: RTF {DURATION_S / wall:6.1f} (goal >= {goal}), "
            f"{per_step * 1e6:5.1f} us/step = {per_step / bare:4.1f} x bare stepping "
            f"(overhead {per_step / bare - 1:4.1f} x, goal <= 0.5 x)"
        )


if __name__ == "__main__":
    main()
