"""docs/interfaces.md's topic table, made from the topic contract (`xt28_common.topics`): the
one place a topic's name, type, frame, content, rate and QoS are written. `python -m
xt28_common.contract_doc` rewrites the table in the file; a test holds the file to it."""

from __future__ import annotations

import sys
from pathlib import Path

from xt28_common import topics

BEGIN = ("<!-- The topic table is generated from xt28_common/topics.py by "
         "`python -m xt28_common.contract_doc`: edit it there. -->")  # fmt: skip
END = "<!-- End of the generated topic table. -->"
GROUPS = (
    ("The machine's sensors (the simulator, or the machine's driver)",
     (topics.CLOCK, topics.CHASSIS_IMU, topics.ARM_STATES, topics.CYLINDER_STATES)),
    ("The commands (`controller_node`)", topics.COMMAND_TOPICS),
    ("The robot and the ground truth (the simulator; never for controllers)",
     (topics.SEAT_IMU, topics.JOINT_STATES, topics.ODOMETRY, topics.WHEEL_LOADS,
      topics.STATIC_WHEEL_LOADS, topics.TF, topics.TF_STATIC, topics.ROBOT_DESCRIPTION,
      topics.TERRAIN)),
    ("Safety and results",
     (topics.ESTOP, topics.DIAGNOSTICS, topics.SIM_RESULT, topics.RECORDER_DONE,
      topics.METRICS_SUMMARY, topics.OPTIMIZER_FRONT, topics.OPTIMIZER_DONE)),
    ("What a live view adds (`--foxglove`)", (topics.SEAT_WEIGHTED,)),
)  # fmt: skip


def qos_text(qos: topics.Qos) -> str:
    history = "keep all" if qos.history == "keep_all" else f"keep last {qos.depth}"
    parts = [qos.reliability.replace("_", " "), history]
    if qos.durability == "transient_local":
        parts.append("transient local")
    return ", ".join(parts)


def topic_table() -> str:
    """The generated section, markers included."""
    lines = [BEGIN, "", f"Contract version {topics.CONTRACT_VERSION} (in every bag's custom data, "
             "`contract`).", ""]  # fmt: skip
    for title, group in GROUPS:
        lines += [f"### {title}", "", "| topic | type | frame | content | rate | QoS |",
                  "|---|---|---|---|---|---|"]  # fmt: skip
        for t in group:
            package, _, name = t.type.split("/")
            frame = f"`{t.frame}`" if t.frame else ""
            lines.append(f"| `{t.name}` | {package}/{name} | {frame} | {t.content} | {t.rate} | "
                         f"{qos_text(t.qos)} |")  # fmt: skip
        lines.append("")
    return "\n".join([*lines, END])


def updated(text: str) -> str:
    """`text` (docs/interfaces.md) with its generated section made anew."""
    if BEGIN not in text or END not in text:
        raise ValueError("docs/interfaces.md has no generated topic table (its markers are gone)")
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    return head + topic_table() + tail


def main(argv: list[str] | None = None) -> int:
    path = Path(argv[0] if argv else "docs/interfaces.md")
    text = path.read_text()
    new = updated(text)
    if new != text:
        path.write_text(new)
        print(f"{path}: topic table updated")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
