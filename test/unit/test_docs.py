"""The README and docs say what the code does: examples in an order that works, the topic
contract as `xt28_common.topics` declares it."""

import re
import shlex
from pathlib import Path

import pytest

from xt28_common.topics import CONTRACT

ROOT = Path(__file__).resolve().parents[2]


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
    """docs/interfaces.md against `xt28_common.topics`: every topic named, and each table row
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


def test_the_topic_table_is_the_one_the_contract_makes():
    """docs/interfaces.md's topic table is `python -m xt28_common.contract_doc`'s, and it lists
    every topic of the contract once."""
    from xt28_common import contract_doc

    grouped = [t for _, group in contract_doc.GROUPS for t in group]
    assert sorted(t.name for t in grouped) == sorted(t.name for t in CONTRACT)
    text = (ROOT / "docs" / "interfaces.md").read_text()
    assert text == contract_doc.updated(text), "run python -m xt28_common.contract_doc"


def test_the_sensor_noise_table_gives_what_calibrate_takes():
    from xt28_opt.calibration.measurement import MACHINE_NOISE

    text = (ROOT / "docs" / "interfaces.md").read_text()
    for signal, sigma in MACHINE_NOISE.items():
        (row,) = [line for line in text.splitlines() if f"| `{signal}` |" in line]
        assert f"| {sigma:g} " in row, (signal, row)


CONTROL_ROWS = {  # docs/control.md's row label: golden run
    **{f"track, {label}": f"track_{run}" for label, run in (
        ("passive", "passive"), ("semi-active EGH", "semi_active_egh"),
        ("semi-active L-EGH", "semi_active_l_egh"), ("active EGH", "active_egh"),
        ("active L-EGH", "active_l_egh"))},
    "class F 6 km/h, passive": "class_f_passive",
    **{f"class F, {label}": f"class_f_{run}" for label, run in (
        ("semi-active EGH", "semi_active_egh"), ("semi-active L-EGH", "semi_active_l_egh"),
        ("active EGH", "active_egh"), ("active L-EGH", "active_l_egh"))},
}  # fmt: skip


def test_the_controller_table_quotes_the_golden_runs():
    """docs/control.md's table: a_v, Nt, roll and pitch r.m.s. as the golden runs give them."""
    from golden import golden

    runs = golden()["runs"]
    rows = {}
    for line in (ROOT / "docs" / "control.md").read_text().splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if cells[0] in CONTROL_ROWS:
            rows[cells[0]] = cells[1:]
    assert sorted(rows) == sorted(CONTROL_ROWS)
    for label, cells in rows.items():
        run = runs[CONTROL_ROWS[label]]
        expected = [f"{run['a_v']:.3f}", f"{run['nt_kn']:.1f}", f"{run['roll_rms_rad']:.4f}",
                    f"{run['pitch_rms_rad']:.4f}"]  # fmt: skip
        assert cells == expected, label


def test_the_verification_table_quotes_the_golden_runs():
    """docs/validation.md's unsuspended and passive runs: a_v, VDV, Nt of the golden runs."""
    from golden import golden

    runs = golden()["runs"]
    text = (ROOT / "docs" / "validation.md").read_text()
    for terrain, label in (("track", "test track, point tyre, a_v / VDV / Nt"),
                           ("class_f", "class F, 6 km/h, 40 s, point tyre")):  # fmt: skip
        row = next(line for line in text.splitlines() if line.startswith(f"| {label} |"))
        parts = [
            f"{s} {r['a_v']:.2f}{' m/s²' if s == 'unsuspended' else ''}, {r['vdv']:.2f}, "
            f"{r['nt_kn']:.1f} kN"
            for s, r in (("unsuspended", runs[f"{terrain}_unsuspended"]),
                         ("passive", runs[f"{terrain}_passive"]))
        ]  # fmt: skip
        assert row == f"| {label} | {'; '.join(parts)} |"


def test_the_run_options_table_is_the_options_specs():
    """docs/usage.md's table of the run options is what their specs generate."""
    from xt28_cli.run_options import options_table

    assert options_table() in (ROOT / "docs" / "usage.md").read_text(encoding="utf-8"), (
        "docs/usage.md's run options table is out of date; put in:\n" + options_table()
    )
