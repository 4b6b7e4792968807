"""Evaluations through the node graph: the optimiser restarts runs as it would on a rig.

For each design the simulator node gets the run and the design's machine values as parameters,
the controller node its strategy and gains (cleaned up, reconfigured and activated, so each run
starts from a fresh estimator), the recorder node the run's bag folder; then `~/reset` and
`~/start`, and the result comes back on `sim/result`. The scores are those of an in-process
evaluation (`evaluation.scores`), so both paths fill the same study table.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable, Sequence

from lifecycle_msgs.msg import Transition

from xt28_common import topics
from xt28_control.gains import DEFAULT_GAINS
from xt28_opt.evaluators import Evaluator
from xt28_opt.study.evaluation import Task, scored_row
from xt28_sim.model.suspension_kinds import suspension_kind
from xt28_sim.ros.graph_launcher import GraphError, Launcher, controller_clock

GRAPH_NODES = ("xt28_sim", "xt28_controller", "xt28_recorder")


def initial_parameters(control_period_s: float) -> dict[str, dict]:
    """The graph's nodes at rest: a lockstep simulator, a controller on sim time, a recorder."""
    return {
        "xt28_sim": {"mode": "lockstep", "controller": "none"},
        "xt28_controller": controller_clock(control_period_s, lockstep=True),
        "xt28_recorder": {},
    }


class GraphEvaluator(Evaluator):
    """An `Evaluator` whose runs go through the simulator and controller nodes, one at a time."""

    where = "the ROS 2 node graph (simulator, controller and recorder nodes)"

    def __init__(self, launcher: Launcher) -> None:
        self.launcher = launcher

    def map(self, f: Callable, tasks: Sequence[Task], on_result) -> list[dict]:
        """Each task's row from a run of the graph (f, the in-process evaluation, is not used)."""
        return super().map(self.evaluate, tasks, on_result)

    def evaluate(self, task: Task) -> dict:
        return scored_row(task, lambda: self._run(task), failures=(GraphError,))

    def _run(self, task: Task) -> dict:
        launcher, space = self.launcher, task.space
        values = space.values(task.x)
        machine = {k: v for k, v in values.items() if not k.startswith("gains.")}
        gains = DEFAULT_GAINS.replace(
            **{k.removeprefix("gains."): v for k, v in values.items() if k.startswith("gains.")}
        )
        options = dataclasses.replace(task.options, suspension=space.suspension)
        overrides = [*options.overrides, *(f"{k}={v!r}" for k, v in machine.items())]
        commanded = space.strategy != "none" and suspension_kind(space.suspension).commanded
        launcher.latest.clear()
        launcher.set_parameters(
            "xt28_sim",
            dataclasses.replace(options, overrides=overrides).node_parameters()
            | {"controller": space.strategy if commanded else "none"},
        )
        if commanded:
            state = launcher.lifecycle_state("xt28_controller")
            if state == "active":
                launcher.transition("xt28_controller", Transition.TRANSITION_DEACTIVATE)
            if state in ("active", "inactive"):
                launcher.transition("xt28_controller", Transition.TRANSITION_CLEANUP)
            launcher.set_parameters(
                "xt28_controller",
                {
                    "strategy": space.strategy,
                    "suspension": space.suspension,
                    "params_file": options.params_file,
                    "overrides": overrides or [""],
                    **{f"gains.{k}": float(v) for k, v in dataclasses.asdict(gains).items()},
                },
            )
            launcher.transition(
                "xt28_controller", Transition.TRANSITION_CONFIGURE, Transition.TRANSITION_ACTIVATE
            )
        custom = {"controller_gains": dataclasses.asdict(gains)} if commanded else {}
        launcher.set_parameters(
            "xt28_recorder",
            {
                "suspension": space.suspension,
                "commanded": commanded,
                "custom_data": json.dumps(custom),
                "bag": task.bag,
            },
        )
        launcher.trigger("xt28_sim/reset", idempotent=True)  # before a start, a rebuild
        launcher.start_run(commanded, metrics=False)
        limit = 60.0 + 20.0 * options.duration_s
        launcher.spin_until(lambda: len(launcher.latest) == 2, limit, "the run and its bag")
        return launcher.latest[topics.SIM_RESULT.name]
