"""The XT28 control stack as a launch_ros graph: `ros2 launch xt28 xt28.launch.py`.

For a colcon or apt install of ROS 2 Jazzy (launch and launch_ros are not among the PyPI wheels;
there `xt28 run --params-file ...` runs the same graph from the same config files). The
simulator, recorder and metrics nodes take config/run.yaml and config/machine.yaml; the
controller, a lifecycle node, takes config/controller.yaml and config/machine.yaml, is
configured at once and activated when it reaches `inactive` (launch_ros' lifecycle events); the
simulator starts when the controller is active and runs as soon as it sees its subscribers
(`autostart`, `expected_subscribers`). Nothing is remapped: /clock, /tf and /diagnostics are at
the root, where `use_sim_time` nodes and the tools expect them. Give other files with
`machine:=FILE controller:=FILE run:=FILE`; the run's metrics: `ros2 service call
/xt28_metrics/summary std_srvs/srv/Trigger`.
"""

from pathlib import Path

import launch
import launch.actions
import launch.events
import launch_ros.actions
import launch_ros.event_handlers
import launch_ros.events.lifecycle
from ament_index_python.packages import get_package_share_directory
from launch.substitutions import LaunchConfiguration
from lifecycle_msgs.msg import Transition

PACKAGE = "xt28"
CONFIG_FILES = ("machine", "controller", "run")
"""The launch arguments, each a params file of share/xt28/config (config/ in the source)."""


def generate_launch_description() -> launch.LaunchDescription:
    config = Path(get_package_share_directory(PACKAGE)) / "config"
    arguments = [
        launch.actions.DeclareLaunchArgument(
            name, default_value=str(config / f"{name}.yaml"), description=f"the {name} params file"
        )
        for name in CONFIG_FILES
    ]
    machine, controller_file, run = (LaunchConfiguration(name) for name in CONFIG_FILES)
    node = launch_ros.actions.Node
    controller = launch_ros.actions.LifecycleNode(
        package=PACKAGE, executable="controller_node", name="xt28_controller", namespace="",
        parameters=[machine, controller_file], output="screen",
    )  # fmt: skip
    simulator = node(package=PACKAGE, executable="sim_node", name="xt28_sim",
                     parameters=[machine, run], output="screen")  # fmt: skip
    recorder = node(package=PACKAGE, executable="recorder_node", name="xt28_recorder",
                    parameters=[run], output="screen")  # fmt: skip
    metrics = node(package=PACKAGE, executable="metrics_node", name="xt28_metrics",
                   parameters=[run], output="screen")  # fmt: skip

    def transition(transition_id: int) -> launch.actions.EmitEvent:
        return launch.actions.EmitEvent(event=launch_ros.events.lifecycle.ChangeState(
            lifecycle_node_matcher=launch.events.matches_action(controller),
            transition_id=transition_id))  # fmt: skip

    def on_reaching(state: str, *entities) -> launch.actions.RegisterEventHandler:
        handler = launch_ros.event_handlers.OnStateTransition(
            target_lifecycle_node=controller, goal_state=state, entities=list(entities)
        )
        return launch.actions.RegisterEventHandler(handler)

    return launch.LaunchDescription([
        *arguments,
        on_reaching("inactive", transition(Transition.TRANSITION_ACTIVATE)),
        on_reaching("active", simulator),
        recorder,
        metrics,
        controller,
        transition(Transition.TRANSITION_CONFIGURE),
    ])  # fmt: skip
