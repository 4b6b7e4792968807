"""`xt28 sweep` end to end on a study's folder: its terrains, its verified designs, its outputs."""

import csv
import json

import pytest

from xt28_cli.main import main as xt28
from xt28_opt.study.config import preset

STIFF = {"suspension.spring_stiffness_n_per_m": 3.0e6, "suspension.damping_n_s_per_m": 2.0e5}


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    """A study folder (the quick preset's terrains, a stiff verified passive design) swept at
    0.5 and 1 m/s, and the same at the machine file's design."""
    root = tmp_path_factory.mktemp("sweep")
    study = root / "study"
    study.mkdir()
    config = preset("quick")
    (study / "study.json").write_text(json.dumps(config.as_dict()))
    verified = {"problem": "passive", "parameters": STIFF}
    (study / "table1.json").write_text(json.dumps({t: {"passive": verified}
                                                   for t in config.terrains}))  # fmt: skip
    runs = {}
    for name, extra in (("study", ["--study", str(study)]), ("file", [])):
        out = root / name
        assert xt28(["sweep", "--speed", "0.5:1:0.5", "--systems", "passive", "--hours", "2",
                     "--workers", "1", "--out", str(out), *extra]) == 0  # fmt: skip
        runs[name] = out
    return runs


def rows_of(out):
    with (out / "sweep.csv").open() as stream:
        return list(csv.DictReader(stream))


def test_every_terrain_at_every_speed_and_the_highest_speed_follows_the_rows(swept):
    rows = rows_of(swept["study"])
    assert sorted((r["terrain"], float(r["speed_m_s"])) for r in rows) == sorted(
        (t, s) for t in preset("quick").terrains for s in (0.5, 1.0)
    )
    found = json.loads((swept["study"] / "sweep.json").read_text())
    assert found["hours"] == 2.0 and found["speeds_m_s"] == [0.5, 1.0]
    for terrain, systems in found["highest"].items():
        compliant = {float(r["speed_m_s"]): r["compliant"] == "True" for r in rows
                     if r["terrain"] == terrain}  # fmt: skip
        best = systems["passive"]["highest_compliant_m_s"]
        expected = None if not compliant[0.5] else (1.0 if compliant[1.0] else 0.5)
        assert best == expected
    assert (swept["study"] / "sweep.md").read_text().startswith("### ")
    assert all((swept["study"] / f"sweep_{t}.png").stat().st_size > 10_000
               for t in preset("quick").terrains)  # fmt: skip


def test_a_studys_verified_design_is_what_runs(swept):
    """The stiff verified design rides harder than the machine file's at every point."""
    study, file = rows_of(swept["study"]), rows_of(swept["file"])
    for a, b in zip(study, file, strict=True):
        assert (a["terrain"], a["speed_m_s"]) == (b["terrain"], b["speed_m_s"])
        assert float(a["a_v_m_s2"]) > float(b["a_v_m_s2"])
