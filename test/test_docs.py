"""The README and docs say what the code does: examples in an order that works, the topic
contract as `xt28_sim.model.topics` declares it."""

import re
import shlex
from pathlib import Path

import pytest

from xt28_sim.model.topics import CONTRACT

ROOT = Path(__file__).resolve().parents[1]


def shell_blocks(text: str) -> list[list[str]]:
    """The commands of each ```sh block (continuation lines joined, comments dropped)."""
    blocks = []
    for body in re.findall(r"```sh\n(.*?)```", text, re.S):
        joined = body.replace("\\\n", " ")
        blocks.append([line.split("#", 1)[0].strip() for line in joined.splitlines()])
    return blocks


@pytest.mark.parametrize("guide", ["README.md", "docs/usage.md"])
def test_readme_examples_read_bags_made_above_them(guide):
    """A command reading a run's bag comes after the command that makes it."""
    for commands in shell_blocks((ROOT / guide).read_text()):
        made: set[str] = set()
        for command in commands:
            if not command.startswith("xt28 "):
                continue
            words = shlex.split(command)
            if "--out" in words:
                made.add(words[words.index("--out") + 1])
            if words[1] in ("replay", "metrics") and words[2].endswith("/bag"):
                run = words[2].removesuffix("/bag")
                assert run in made, f"{command!r} reads {run} before a command makes it"


def test_interface_contract_describes_every_topic_with_its_type_and_qos():
    """docs/interfaces.md against `xt28_sim.model.topics`: every topic named, and each table row
    that names one gives its type (unless "as above"), its depth and its durability."""
    text = (ROOT / "docs" / "interfaces.md").read_text()
    for topic in CONTRACT:
        assert f"`{topic.name}`" in text, f"docs/interfaces.md does not name {topic.name}"
        package, _, kind = topic.type.split("/")
        rows = [line for line in text.splitlines()
                if line.startswith("|") and f"`{topic.name}`" in line.split("|")[1]]  # fmt: skip
        for row in rows:
            cells = [c.strip() for c in row.split("|")[2:]]
            assert "as above" in cells[0] or f"{package}/{kind}" in cells[0], (topic.name, row)
            depths = [int(d) for d in re.findall(r"keep last (\d+)", row)]
            assert depths in ([], [topic.qos.depth]), (topic.name, row)
            latched = topic.qos.durability == "transient_local"
            assert ("transient local" in row) == latched, (topic.name, row)
