"""The README and docs say what the code does: examples in an order that works, the topic
contract's QoS as the nodes declare it."""

import re
import shlex
from pathlib import Path

from xt28_sim.io.run_bag import TOPICS

ROOT = Path(__file__).resolve().parents[1]


def shell_blocks(text: str) -> list[list[str]]:
    """The commands of each ```sh block (continuation lines joined, comments dropped)."""
    blocks = []
    for body in re.findall(r"```sh\n(.*?)```", text, re.S):
        joined = body.replace("\\\n", " ")
        blocks.append([line.split("#", 1)[0].strip() for line in joined.splitlines()])
    return blocks


def test_readme_examples_read_bags_made_above_them():
    """A command reading a run's bag comes after the command that makes it."""
    for commands in shell_blocks((ROOT / "README.md").read_text()):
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


def test_interface_contract_gives_each_topic_the_qos_the_nodes_declare():
    text = (ROOT / "docs" / "interfaces.md").read_text()
    for topic in TOPICS:
        rows = [line for line in text.splitlines()
                if line.startswith("|") and f"`{topic.name}`" in line.split("|")[1]]  # fmt: skip
        for row in rows:
            depths = [int(d) for d in re.findall(r"keep last (\d+)", row)]
            assert depths in ([], [topic.qos.depth]), (topic.name, row)
