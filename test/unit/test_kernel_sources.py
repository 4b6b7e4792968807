"""The kernel cache's key: the code the kernels read, and only that."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from xt28_sim.model import kernel_sources
from xt28_sim.model.kernel_sources import kernel_digest, kernel_modules

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def tree(tmp_path):
    """A copy of xt28's packages to edit."""
    for package in ROOT.glob("xt28_*"):
        shutil.copytree(
            package, tmp_path / package.name, ignore=shutil.ignore_patterns("*.so", "__pycache__")
        )
    return tmp_path


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text(encoding="utf-8")
    assert old in text, f"{old!r} is not in {path}"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")


def test_the_kernels_read_their_modules_and_what_those_import_not_the_rest(tree):
    read = kernel_modules(tree)
    for module in ("xt28_sim.physics.tires", "xt28_sim.physics.stepping", "xt28_control.laws",
                   "xt28_sim.model.geometry", "xt28_sim.model.compiled"):  # fmt: skip
        assert module in read
    for module in ("xt28_sim.io.bag_reader", "xt28_sim.run.runner", "xt28_cli.main",
                   "xt28_control.ros.controller_node", "xt28_opt.study.study"):  # fmt: skip
        assert module not in read


@pytest.mark.parametrize(
    ("module", "old", "new"),
    [
        ("xt28_sim/io/bag_reader.py", '"""', '"""An edited docstring. '),  # the case
        ("xt28_sim/io/bag_reader.py", "\nimport ", "\nimport os  # a new import\nimport "),
        ("xt28_sim/physics/tires.py", '"""', '"""An edited docstring. '),
        ("xt28_sim/physics/tires.py", "\nimport ", "\n# a comment\n\nimport "),
        ("xt28_sim/ros/sim_node.py", "\nimport ", "\nimport os\nimport "),
    ],
)
def test_an_edit_no_kernel_sees_keeps_the_cache(tree, module, old, new):
    before = kernel_digest(tree)
    _edit(tree / module, old, new)
    assert kernel_digest(tree) == before


@pytest.mark.parametrize(
    ("module", "old", "new"),
    [
        ("xt28_common/gravity.py", "G_M_S2 = 9.81", "G_M_S2 = 9.80665"),  # a constant read
        (
            "xt28_sim/physics/tires.py",
            "\nimport ",
            "\nimport os\nimport ",
        ),  # code of a kernel module
    ],
)
def test_an_edit_of_what_kernels_read_starts_a_fresh_cache(tree, module, old, new):
    before = kernel_digest(tree)
    _edit(tree / module, old, new)
    assert kernel_digest(tree) != before


def test_unedited_modules_are_not_parsed_again(tree, tmp_path, monkeypatch):
    memo = tmp_path / "cache" / "sources.json"
    first = kernel_digest(tree, memo)
    assert memo.is_file()
    parsed = []
    analyse = kernel_sources._analyse
    monkeypatch.setattr(kernel_sources, "_analyse", lambda *a: parsed.append(a[0]) or analyse(*a))
    assert kernel_digest(tree, memo) == first
    assert parsed == []
    _edit(tree / "xt28_sim/physics/tires.py", '"""', '"""Edited. ')
    assert kernel_digest(tree, memo) == first
    assert parsed == [tree / "xt28_sim/physics/tires.py"]
