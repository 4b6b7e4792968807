"""The run options' glue, generated from their specs: each a flag that sets its field, the
terrain-only ones refused elsewhere, the same text on the command line and on the node."""

from __future__ import annotations

import argparse
import dataclasses

import pytest

from xt28_cli.run_options import add_run_options, given_options, help_of, run_option_fields
from xt28_common.errors import InputError
from xt28_sim.run.options import TERRAIN_CHOICES, RunOptions, option_spec

SAMPLES = {"float": 1.25, "int": 3, "str": None, "list[str]": ["tire.radius_m=0.7"]}


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser()
    add_run_options(parser)
    return parser


def _sample(f: dataclasses.Field) -> object:
    spec = option_spec(f)
    if spec.choices is not None:
        return spec.choice_names()[-1]
    return SAMPLES[f.type] if SAMPLES[f.type] is not None else "given.csv"


@pytest.mark.parametrize("f", run_option_fields(), ids=lambda f: f.name)
def test_each_option_is_a_flag_that_sets_its_field(f):
    value = _sample(f)
    words = [option_spec(f).flag, *(value if isinstance(value, list) else [str(value)])]
    others = {"speed_m_s": ["--speed", "1"], "duration_s": ["--duration", "14"]}
    required = [w for name, flag in others.items() if name != f.name for w in flag]
    args = _parser().parse_args([*words, *required])
    given = given_options(args)
    assert given[f.name] == value
    assert set(given) <= {f.name, "speed_m_s", "duration_s"}  # nothing else counts as given
    assert option_spec(f).text() in " ".join(help_of(f).split())


def test_an_option_of_one_terrain_is_refused_for_another():
    assert TERRAIN_CHOICES["iso8608"].options == ("road_class", "seed", "level_m", "fade_m")
    assert TERRAIN_CHOICES["track"].options == ("obstacle_height_scale", "obstacle_length_scale")
    args = _parser().parse_args(["--speed", "1", "--duration", "14", "--class", "E"])
    given = given_options(args)
    with pytest.raises(InputError, match="road_class only apply to the iso8608 terrain"):
        RunOptions(**given).check_applicable(set(given))


def test_speed_and_duration_are_required_and_the_rest_default():
    with pytest.raises(SystemExit):
        _parser().parse_args(["--speed", "1"])
    given = given_options(_parser().parse_args(["--speed", "1", "--duration", "14"]))
    assert RunOptions(**given) == RunOptions(speed_m_s=1.0, duration_s=14.0)


def test_the_cheap_checks_build_no_terrain_and_refuse_what_cannot_run(monkeypatch, tmp_path):
    """What the simulator node does on a parameter set: no terrain or plant built (the run is
    built once, at ~/reset), yet every value that cannot make a run is refused."""

    def no_build(self):
        raise AssertionError("a terrain was built")

    monkeypatch.setattr(RunOptions, "terrain_profile", no_build)
    options = RunOptions(speed_m_s=1.667, duration_s=60.0, terrain="iso8608", seed=7)
    assert options.checked().tire.radius_m > 0.0  # the machine file, loaded and returned
    bad = {"tire": "square", "terrain": "moon", "suspension": "hover", "speed_m_s": -1.0,
           "exposure_hours": -1.0, "profile": str(tmp_path / "none.csv"),
           "overrides": ["chassis.mass_kg=-5"], "obstacle_height_scale": 2.0}  # fmt: skip
    for name, value in bad.items():
        with pytest.raises(InputError):
            dataclasses.replace(options, **{name: value}).checked()
