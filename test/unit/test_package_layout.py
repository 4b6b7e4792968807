"""The repository is one ament_python ROS 2 package `xt28` that colcon and pip can both build."""

import configparser
import xml.etree.ElementTree as ET
from importlib import metadata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_package_xml_is_format_3_ament_python():
    root = ET.parse(ROOT / "package.xml").getroot()
    assert root.tag == "package" and root.get("format") == "3"
    assert root.findtext("name") == "xt28"
    assert root.find("export/build_type").text == "ament_python"
    # Its dependencies against what the code imports: test_package_manifest.


def test_scripts_install_under_lib_xt28_for_ros2_run():
    cfg = configparser.ConfigParser()
    cfg.read(ROOT / "setup.cfg")
    assert cfg["develop"]["script_dir"] == "$base/lib/xt28"
    assert cfg["install"]["install_scripts"] == "$base/lib/xt28"
    assert (ROOT / "resource" / "xt28").is_file()


def test_python_packages_and_folders():
    for package in ("xt28_sim", "xt28_control", "xt28_metrics", "xt28_opt"):
        assert (ROOT / package / "__init__.py").is_file(), package
    assert (ROOT / "bags" / ".gitkeep").is_file()


def test_umbrella_command_is_a_console_script():
    scripts = {e.name: e.value for e in metadata.entry_points(group="console_scripts")}
    assert scripts.get("xt28") == "xt28_cli.main:main"
    assert scripts.get("controller_node") == "xt28_control.ros.controller_node:main"
    assert scripts.get("metrics_node") == "xt28_metrics.ros.metrics_node:main"
    assert scripts.get("sim_node") == "xt28_sim.ros.sim_node:main"
    assert scripts.get("recorder_node") == "xt28_sim.ros.recorder_node:main"
    assert scripts.get("optimizer_node") == "xt28_opt.ros.optimizer_node:main"


@pytest.mark.ros
def test_controller_node_does_not_load_the_simulator():
    """On the machine the controller runs without pybullet."""
    import subprocess
    import sys

    code = "import sys, xt28_control.ros.controller_node; print('pybullet' in sys.modules)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip().splitlines()[-1] == "False"


@pytest.mark.ros
def test_graph_nodes_are_registered_components():
    from rclpy.node import Node

    from xt28_sim.ros.graph_launcher import GraphError, graph_node

    for name in ("xt28_sim", "xt28_controller", "xt28_metrics", "xt28_recorder"):
        entry = graph_node(name)
        assert issubclass(entry.load(), Node), name
        assert 'if __name__ == "__main__":' in Path(entry.load().__module__.replace(".", "/")
                                                    + ".py").read_text(), name  # fmt: skip
    with pytest.raises(GraphError, match=r"no graph node 'xt28_fly' .*xt28_controller"):
        graph_node("xt28_fly")
