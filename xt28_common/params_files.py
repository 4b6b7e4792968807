"""ROS 2 params files (`--ros-args --params-file`, launch files' `parameters=`) read without
rclpy: `node: {ros__parameters: {...}}` sections, `/**` for every node, nested mappings as
dotted names (`gains: {k_sky: 1}` is `gains.k_sky`), as rcl reads them. `xt28 run` applies the
files the launch file passes, so both take the same config (config/*.yaml)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from xt28_common.errors import InputError
from xt28_common.yaml_file import read_mapping

WILDCARD = "/**"


def _flat(values: dict, prefix: str = "") -> dict[str, object]:
    out: dict[str, object] = {}
    for key, value in values.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out |= _flat(value, f"{name}.")
        else:
            out[name] = value
    return out


def read_params_file(path: str | Path) -> dict[str, dict[str, object]]:
    """Node name (or `/**`) -> its parameters, of one params file."""
    path = Path(path)
    document = read_mapping(path, "params file", "a mapping of node names to ros__parameters")
    nodes = {}
    for node, section in document.items():
        if not isinstance(section, dict) or not isinstance(section.get("ros__parameters"), dict):
            raise InputError(f"{path}: {node!r} has no `ros__parameters:` mapping")
        nodes[str(node)] = _flat(section["ros__parameters"])
    return nodes


def node_parameters(files: Sequence[str | Path], node: str) -> dict[str, object]:
    """What params files set for `node` (named with or without its namespace), later files and
    a node's own section over `/**`, as rcl applies them."""
    values: dict[str, object] = {}
    for path in files:
        sections = read_params_file(path)
        values |= sections.get(WILDCARD, {})
        for name, section in sections.items():
            if name != WILDCARD and name.rstrip("/").rsplit("/", 1)[-1] == node:
                values |= section
    return values
