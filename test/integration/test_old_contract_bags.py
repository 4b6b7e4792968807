"""A bag of contract version 1 (recorded by xt28 before the ROS face: loads and commands in
JointState, a PoseStamped truth, no /tf; test/data/contract_1, a 2 s semi-active EGH run of
81fd453) still gives its metrics, its controller check and its replay."""

import json
import time
from pathlib import Path

import pytest

from xt28_control.regression import check_controller
from xt28_sim.io.bag_reader import read_metadata
from xt28_sim.io.recorded_run import decode_run_bag, metrics_from_bag

OLD = Path(__file__).parents[1] / "data" / "contract_1"
METRICS = ("a_v", "vdv_max_unfactored", "a8", "nt_n")


def test_an_old_bag_is_of_contract_1():
    custom = read_metadata(OLD / "bag")["custom_data"]
    assert "contract" not in custom  # version 1 wrote none
    topics = decode_run_bag(OLD / "bag")
    assert "/truth/chassis_pose" in topics and "/tf" not in topics
    assert "/cylinders/damping_command" in topics


def test_an_old_bag_gives_its_run_s_metrics():
    recorded = json.loads((OLD / "metrics.json").read_text())
    report = metrics_from_bag(OLD / "bag").report
    for key in METRICS:
        assert report[key] == pytest.approx(recorded[key], rel=1e-9), key
    assert report["nt_reference"] == "static wheel loads"


def test_an_old_bag_s_controller_is_reproduced():
    check = check_controller(OLD / "bag")
    assert check["commands"] > 400 and check["max_relative_difference"] == 0.0


@pytest.mark.live
def test_an_old_bag_replays_every_topic():
    import threading

    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from sensor_msgs.msg import JointState

    from xt28_sim.ros.bag_player import replay

    count = sum(len(v) for v in decode_run_bag(OLD / "bag").values())
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        listener = rclpy.create_node("listener", context=context)
        player = rclpy.create_node("player", context=context)
        loads = []
        listener.create_subscription(JointState, "truth/wheel_loads", loads.append, 1000)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(listener)
        threading.Thread(target=executor.spin, daemon=True).start()
        time.sleep(0.5)  # discovery
        warnings = []
        assert replay(player, OLD / "bag", rate=20.0, warn=warnings.append) == count
        deadline = time.monotonic() + 5.0
        while len(loads) < 500 and time.monotonic() < deadline:
            time.sleep(0.05)
        executor.shutdown()
        assert len(loads) == 500 and not warnings  # every type of the old contract still known
        assert loads[0].name[0] == "wheel_fl" and loads[0].effort[0] > 3e4
    finally:
        rclpy.shutdown(context=context)
