"""package.xml declares what the product code imports: `rosdep install` on a colcon machine
leaves xt28 importable, and what rosdep has no key for the README says how to install."""

import ast
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).parents[2]
KEYS = {
    "numpy": "python3-numpy",
    "scipy": "python3-scipy",
    "yaml": "python3-yaml",
    "matplotlib": "python3-matplotlib",
    "pybullet": "python3-pybullet-pip",
    "numba": "python3-numba",
    "llvmlite": "python3-numba",  # numba's compiler, installed with it
    "rosbags": "python3-rosbags-pip",
}
"""Each imported library's rosdep key (ros/rosdistro's rosdep/python.yaml)."""
NO_KEY = {"mcap": "mcap", "pymoo": "pymoo", "distributed": "distributed",
          "zstandard": "zstandard", "lz4": "lz4", "foxglove": "foxglove-sdk",
          "can": "python-can", "cantools": "cantools"}  # fmt: skip
"""Libraries rosdep has no key for, or none new enough (module: PyPI name): the README's apt
section installs them with pip."""


def _imports() -> set[str]:
    """Top-level modules the product code (and the launch file) imports, the standard library
    and xt28 aside."""
    found = set()
    for path in [*ROOT.glob("xt28_*/**/*.py"), *ROOT.glob("launch/*.py")]:
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                found |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                found.add(node.module.split(".")[0])
    return {m for m in found if m not in sys.stdlib_module_names and not m.startswith("xt28")}


def _depends() -> set[str]:
    manifest = ET.parse(ROOT / "package.xml").getroot()
    return {e.text for e in manifest if e.tag in ("depend", "exec_depend")}


def _apt_section() -> str:
    """The README's section for machines with ROS from apt, its words joined by single spaces."""
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    section = readme.split("## On a machine with ROS 2 Jazzy from apt", 1)[1].split("\n## ", 1)[0]
    return " ".join(section.split())


def test_every_import_is_declared_or_installed_by_the_readme():
    depends, apt = _depends(), _apt_section()
    for module in sorted(_imports()):
        if module in NO_KEY:
            assert f"`{NO_KEY[module]}`" in apt, f"{module}: the README's apt section must name it"
        else:  # a ROS package is its own key
            assert KEYS.get(module, module) in depends, f"{module}: not in package.xml"
    assert f"pip install {' '.join(NO_KEY.values())}" in apt


def test_the_manifest_names_no_key_that_nothing_imports():
    from xt28_common.topics import CONTRACT

    used = {KEYS.get(m, m) for m in _imports()}
    ros_messages = {t.type.split("/")[0] for t in CONTRACT}  # the topics' types, by name
    assert _depends() - used <= ros_messages
    assert ros_messages <= _depends(), "every type of the topic contract is a dependency"
