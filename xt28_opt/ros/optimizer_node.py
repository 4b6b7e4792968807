"""`optimizer_node`: runs a study from a config and publishes its progress (a batch-job node).

Parameters: `config` (a study YAML, or the preset `quick` / `full`), `out` (the study folder),
`resume`, and where the runs go: `graph` true restarts them through the simulator, controller
and recorder nodes' parameters, lifecycle and reset/start services (made in this process, see
`graph_evaluator`), otherwise `workers` local processes or the Dask scheduler `dask`.

Publishes `/diagnostics` (status `xt28 optimizer`: problem, generation, evaluations,
hypervolume), `optimizer/front` (std_msgs/Float64MultiArray, one row per design of the current
front: a_v m/s², Nt kN) and at the end `optimizer/done` (std_msgs/String, latched: the report's
folder). Unlike the other nodes it works and exits: `main` runs the study and shuts down.

Topics: publishes /diagnostics, optimizer/front, optimizer/done.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import Float64MultiArray, MultiArrayDimension, String

from xt28_common import topics
from xt28_common.errors import InputError
from xt28_common.interrupts import exit_status, raise_on_stop_signals
from xt28_common.ros.contract import publisher
from xt28_common.ros.node_main import node_help, wants_help
from xt28_common.ros.parameters import declare
from xt28_opt.evaluators import make_evaluator
from xt28_opt.optimizer import Progress
from xt28_opt.progress_bar import ProgressBar
from xt28_opt.study.config import StudyConfig, preset
from xt28_opt.study.kernels import compile_study
from xt28_opt.study.report import write_report
from xt28_opt.study.study import Study


class OptimizerNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("xt28_optimizer", **kwargs)
        declare(self, "config", "quick", "study YAML, quick or full")
        declare(self, "out", "", "study folder ('' for bags/study_<name>)")
        declare(self, "resume", False, "continue a killed study")
        declare(self, "graph", False, "runs through the node graph")
        declare(self, "workers", 2, "local worker processes")
        declare(self, "dask", "", "Dask scheduler tcp://HOST:PORT")
        self.diagnostics = publisher(self, topics.DIAGNOSTICS)
        self.front = publisher(self, topics.OPTIMIZER_FRONT)
        self.done = publisher(self, topics.OPTIMIZER_DONE)
        self.bar = ProgressBar()
        self.objectives: tuple[str, ...] = ()
        """The study's objective columns: what the front's columns are."""

    def config(self) -> StudyConfig:
        name = self.get_parameter("config").value
        return preset(name) if name in ("quick", "full") else StudyConfig.from_yaml(name)

    def publish(self, p: Progress) -> None:
        self.bar(p)
        values = {
            "problem": p.problem,
            "generation": f"{p.generation}/{p.n_gen}",
            "evaluations": f"{p.evaluations}/{p.pop_size}",
        }
        if p.hypervolume is not None:
            values["hypervolume"] = f"{p.hypervolume:.6g}"
            rows = p.front.tolist() if p.front is not None else []
            message = Float64MultiArray(data=[v for row in rows for v in row])
            k = len(self.objectives)
            message.layout.dim = [
                MultiArrayDimension(label="designs", size=len(rows), stride=k * len(rows)),
                MultiArrayDimension(label=",".join(self.objectives), size=k, stride=k),
            ]
            self.front.publish(message)
        status = DiagnosticStatus(
            level=DiagnosticStatus.OK,
            name="xt28 optimizer",
            message="optimising",
            values=[KeyValue(key=k, value=v) for k, v in values.items()],
        )
        report = DiagnosticArray(status=[status])
        report.header.stamp = self.get_clock().now().to_msg()
        self.diagnostics.publish(report)

    def run_study(self) -> Path:
        config = self.config()
        self.objectives = config.objective_columns
        out = Path(self.get_parameter("out").value or f"bags/study_{config.name}")
        study = Study(config, out, progress=self.publish, note=self.bar.note)
        dask = self.get_parameter("dask").value or None
        # `with`: an interrupted study stops its workers instead of waiting for their tasks
        with make_evaluator(self.get_parameter("workers").value, dask, self.bar.note) as workers:
            if not dask:  # a cluster's workers keep caches of their own
                compile_study(study, workers)
            graph = _Graph(self) if self.get_parameter("graph").value else None
            try:  # in graph mode the verification runs (detailed tyre, time series) stay on
                evaluator = graph.evaluator if graph is not None else workers  # the workers
                resume = self.get_parameter("resume").value
                result = study.run(evaluator, resume, verifier=workers)
            finally:
                if graph is not None:
                    graph.close()
        folder = write_report(result)
        self.done.publish(String(data=json.dumps({"report": str(folder / "report.html")})))
        return folder


class _Graph:
    """The simulator, controller and recorder nodes of graph mode, with their executor."""

    def __init__(self, optimizer: OptimizerNode) -> None:
        from xt28_common.ros.executors import make_executor
        from xt28_opt.ros.graph_evaluator import GraphEvaluator, initial_parameters
        from xt28_sim.model.params import load_params
        from xt28_sim.ros.graph_launcher import Launcher, make_nodes, unique_namespace

        numerics = load_params().numerics
        parameters = initial_parameters(numerics.physics_step_s * numerics.control_steps)
        namespace = unique_namespace()  # its own: other graphs on the domain do not interfere
        self.nodes = make_nodes(parameters, optimizer.context, namespace)
        self.executor = make_executor("events", optimizer.context)
        for node in [optimizer, *self.nodes]:
            self.executor.add_node(node)
        launcher = Launcher(optimizer, self.executor, parameters, namespace)
        self.evaluator = GraphEvaluator(launcher)

    def close(self) -> None:
        self.executor.shutdown()
        for node in self.nodes:
            node.destroy_node()


def main(args: list[str] | None = None) -> int:
    """Run the study; SIGINT or SIGTERM stop it resumable (workers stopped, table and
    checkpoints kept), exit status 128 + signal."""
    argv = sys.argv[1:] if args is None else args
    if wants_help(argv):
        print(node_help(OptimizerNode, "optimizer_node", __doc__))
        return 0
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    raise_on_stop_signals()  # a batch job: the study unwinds as from Ctrl-C
    node = OptimizerNode()
    code = 0
    try:
        node.get_logger().info(f"study done: {node.run_study()}")
    except InputError as exc:
        node.get_logger().error(str(exc))
        code = 2
    except KeyboardInterrupt as exc:
        node.get_logger().warning(f"interrupted ({exc}): resume with -p resume:=true")
        code = exit_status(exc)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return code


if __name__ == "__main__":
    sys.exit(main())
