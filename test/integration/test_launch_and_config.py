"""launch/xt28.launch.py and config/*.yaml: launch_ros is not on PyPI, so the launch file cannot
run here; what it names is checked instead (every executable, node, parameter and file exists),
the wheel installs both under share/xt28, and `xt28 run` runs the graph from the same files."""

import ast
import json
import subprocess
import sys
import zipfile
from importlib.metadata import entry_points
from pathlib import Path

import pytest

from xt28_cli.main import main
from xt28_common.params_files import WILDCARD, read_params_file
from xt28_sim.model.params import load_params

ROOT = Path(__file__).parents[2]
LAUNCH = ROOT / "launch" / "xt28.launch.py"
CONFIG = ROOT / "config"
SCRIPTS = {e.name for e in entry_points(group="console_scripts")}
GRAPH_NODES = {e.name: e for e in entry_points(group="xt28.nodes")}
CAN_NODES = {"xt28_can_plant", "xt28_can_bridge"}
"""The bus's two ends, which `xt28 run --can` adds: the launch file runs the graph without one."""


def _constants(tree) -> dict:
    """The launch file's module-level constants (PACKAGE, CONFIG_FILES)."""
    return {n.targets[0].id: ast.literal_eval(n.value) for n in tree.body
            if isinstance(n, ast.Assign) and isinstance(n.targets[0], ast.Name)}  # fmt: skip


def _launched() -> list[dict]:
    """The launch file's nodes: the keyword arguments of each Node / LifecycleNode call (names
    of constants resolved), and the launch arguments its `parameters` list."""
    tree = ast.parse(LAUNCH.read_text())
    constants, nodes = _constants(tree), []
    for call in (n for n in ast.walk(tree) if isinstance(n, ast.Call)):
        words = {k.arg: k.value for k in call.keywords}
        if "executable" not in words:
            continue
        node = {k: v.value if isinstance(v, ast.Constant) else constants.get(getattr(v, "id", ""))
                for k, v in words.items()}  # fmt: skip
        node["parameters"] = [ast.unparse(p) for p in words["parameters"].elts]
        nodes.append(node)
    return nodes


def _config_names() -> list[str]:
    return list(_constants(ast.parse(LAUNCH.read_text()))["CONFIG_FILES"])


def test_the_launch_file_names_what_exists():
    names = _config_names()
    assert names == ["machine", "controller", "run"]
    for name in names:
        assert (CONFIG / f"{name}.yaml").is_file(), name
    launched = _launched()
    assert set(GRAPH_NODES) >= CAN_NODES
    assert {n["name"] for n in launched} == set(GRAPH_NODES) - CAN_NODES  # each node, once
    for node in launched:
        assert node["executable"] in SCRIPTS, node
        assert node["package"] == "xt28"
        for parameters in node["parameters"]:  # the launch arguments of the config files
            assert parameters.replace("_file", "") in names, node


@pytest.mark.live
def test_every_parameter_the_config_files_set_is_one_the_node_declares():
    import rclpy

    launched = {n["name"]: [p.replace("_file", "") for p in n["parameters"]] for n in _launched()}
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        for name, files in launched.items():
            node = GRAPH_NODES[name].load()(context=context)
            try:
                for file in files:
                    sections = read_params_file(CONFIG / f"{file}.yaml")
                    for section in (WILDCARD, name):
                        for parameter in sections.get(section, {}):
                            assert node.has_parameter(parameter), (file, name, parameter)
            finally:
                node.destroy_node()
    finally:
        rclpy.shutdown(context=context)


def test_the_controller_s_clock_is_the_one_a_lockstep_graph_gives_it():
    from xt28_sim.ros.graph_launcher import controller_clock

    numerics = load_params().numerics
    period = numerics.physics_step_s * numerics.control_steps
    controller = read_params_file(CONFIG / "controller.yaml")["xt28_controller"]
    for name, value in controller_clock(period, lockstep=True).items():
        assert controller[name] == pytest.approx(value), name


def test_the_wheel_installs_the_launch_and_config_files(tmp_path):
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                    "--quiet", "-w", str(tmp_path), str(ROOT)], check=True, timeout=300,
                   cwd=tmp_path)  # fmt: skip
    (wheel,) = tmp_path.glob("xt28-*.whl")
    files = zipfile.ZipFile(wheel).namelist()
    share = [f.split("/data/", 1)[1] for f in files if ".data/data/share/xt28/" in f]
    assert "share/xt28/launch/xt28.launch.py" in share
    for name in _config_names():
        assert f"share/xt28/config/{name}.yaml" in share
    assert "share/xt28/package.xml" in share


@pytest.mark.live
@pytest.mark.slow
def test_xt28_run_from_the_config_files_is_the_run_they_describe(tmp_path, capfd):
    files = [a for name in _config_names() for a in ("--params-file", str(CONFIG / f"{name}.yaml"))]
    assert (
        main(["run", *files, "--speed", "1", "--duration", "2", "--out", str(tmp_path / "g")]) == 0
    )
    assert (
        main(
            [
                "simulate",
                "--suspension",
                "active",
                "--controller",
                "l_egh",
                "--speed",
                "1",
                "--duration",
                "2",
                "--out",
                str(tmp_path / "s"),
            ]
        )
        == 0
    )  # what run.yaml says
    graph, simulated = (json.loads((tmp_path / d / "metrics.json").read_text()) for d in "gs")
    for key in ("a_v", "vdv_max_unfactored", "nt_n"):
        assert graph[key] == pytest.approx(simulated[key], rel=1e-9), key
    bad = tmp_path / "bad.yaml"
    bad.write_text("xt28_recorder:\n  ros__parameters:\n    suspension: passive\n")
    assert (
        main(
            [
                "run",
                *files,
                "--params-file",
                str(bad),
                "--speed",
                "1",
                "--duration",
                "2",
                "--out",
                str(tmp_path / "b"),
            ]
        )
        == 2
    )
    err = capfd.readouterr().err
    assert "xt28_recorder.suspension is 'passive' in the params files" in err
