"""ament_python package `xt28`: the XT28 suspension tool chain (see README.md)."""

from pathlib import Path

from setuptools import find_packages, setup

PACKAGE = "xt28"

# ROS 2 Jazzy from PyPI wheels, for machines without a system ROS install. On a machine with
# ROS 2 Jazzy from apt, skip this extra: colcon and `ros2 run` use the system's rclpy.
ROS_WHEELS = [
    "ros-jazzy-rclpy==7.1.6",
    "ros-jazzy-common-interfaces==5.3.6",
    "ros-jazzy-std-srvs==5.3.6",
    "ros-jazzy-rmw-fastrtps-cpp==8.4.3",
]

setup(
    name=PACKAGE,
    version="0.1.0",
    description="XT28 pendulum-arm suspension design, optimisation and control on ROS 2",
    packages=find_packages(include=["xt28_*"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/launch", sorted(str(f) for f in Path("launch").glob("*.launch.py"))),
        (f"share/{PACKAGE}/config", sorted(str(f) for f in Path("config").glob("*.yaml"))),
    ],
    python_requires=">=3.11",
    package_data={
        "xt28_sim": ["data/*.csv", "data/*.md", "data/*.yaml"],
        "xt28_opt.study": ["data/*.yaml"],
        "xt28_opt": ["targets/*.yaml"],
        "xt28_common.can": ["*.dbc"],
    },
    install_requires=[
        "numpy>=1.26",
        "scipy>=1.11",
        "pybullet>=3.2.6",
        "PyYAML>=6",
        "matplotlib>=3.8",
        "mcap>=1.2",
        "pymoo>=0.6.2",
        "distributed>=2024.1",  # Dask clusters for parallel studies
        "rosbags>=0.11",  # message decoding and type hashes of bags, no ROS install needed
        "numba>=0.60",  # the compiled per-step models, cached on disk (xt28_sim.model.compiled)
        "foxglove-sdk>=0.30",  # the live view (--foxglove): Foxglove's WebSocket server, no ROS
        "python-can>=4.6",  # the machine's CAN bus (virtual, socketcan, ...): the CAN bridge
        "cantools>=45",  # the bus's database (xt28_common/can/xt28.dbc): frames from signals
    ],
    extras_require={
        "ros": ROS_WHEELS,
        # import-linter: the layer contracts (.importlinter); urdfdom-py: ROS's own URDF parser
        # (urdf_parser_py), which checks the robot model `xt28 urdf` writes independently of it;
        # websockets: a WebSocket client, as Foxglove connects, for the live view's test
        "dev": [
            "pytest>=8",
            "pytest-xdist>=3.5",
            "ruff>=0.6",
            "import-linter>=2.17",
            "urdfdom-py>=1.2",
            "websockets>=13",
        ],
    },
    zip_safe=False,  # numba caches compiled code beside the sources
    maintainer="xt28 developers",
    maintainer_email="xt28-dev@users.noreply.github.com",
    license="Apache-2.0",
    tests_require=["pytest"],
    entry_points={
        "console_scripts": [
            "xt28 = xt28_cli.main:main",
            "controller_node = xt28_control.ros.controller_node:main",
            "metrics_node = xt28_metrics.ros.metrics_node:main",
            "sim_node = xt28_sim.ros.sim_node:main",
            "recorder_node = xt28_sim.ros.recorder_node:main",
            "optimizer_node = xt28_opt.ros.optimizer_node:main",
            "can_bridge_node = xt28_control.ros.can_bridge_node:main",
            "can_plant_node = xt28_sim.ros.can_plant_node:main",
        ],
        # The nodes a run's graph is composed of, by node name: the launcher finds their classes
        # (in-process composition) and modules (one process each) here, as rclcpp_components
        # finds registered components, so it names no other package's module.
        "xt28.nodes": [
            "xt28_sim = xt28_sim.ros.sim_node:SimNode",
            "xt28_controller = xt28_control.ros.controller_node:ControllerNode",
            "xt28_metrics = xt28_metrics.ros.metrics_node:MetricsNode",
            "xt28_recorder = xt28_sim.ros.recorder_node:RecorderNode",
            "xt28_can_plant = xt28_sim.ros.can_plant_node:CanPlantNode",
            "xt28_can_bridge = xt28_control.ros.can_bridge_node:CanBridgeNode",
        ],
    },
)
