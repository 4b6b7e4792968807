"""The run options on the command line and in the docs, generated from their specs
(`xt28_sim.run.options.RunOptions`): one flag per option, its help the option's own text."""

from __future__ import annotations

import argparse
import dataclasses
from collections.abc import Iterable

from xt28_sim.run.options import RunOptions, option_spec

TYPES = {"float": float, "int": int, "str": str}


def run_option_fields(names: Iterable[str] | None = None) -> list[dataclasses.Field]:
    """The options' fields, all or those named, in RunOptions' order."""
    wanted = None if names is None else set(names)
    return [f for f in dataclasses.fields(RunOptions) if wanted is None or f.name in wanted]


def required(f: dataclasses.Field) -> bool:
    """An option without a default (speed, duration)."""
    return f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING


def default_of(f: dataclasses.Field):
    if f.default_factory is not dataclasses.MISSING:
        return f.default_factory()
    return None if required(f) else f.default


def help_of(f: dataclasses.Field) -> str:
    """The option's text, then its default (if it has one worth saying)."""
    default = default_of(f)
    if default in (None, [], ""):
        return option_spec(f).text()
    shown = f"{default:g}" if isinstance(default, float) else default
    return f"{option_spec(f).text()} (default {shown})"


def add_run_options(
    parser: argparse.ArgumentParser | argparse._ArgumentGroup,
    names: Iterable[str] | None = None,
    require: bool = True,
) -> None:
    """A flag for each option (those named): none given is None, so that what a user gave is
    known; an option without a default is required if `require`."""
    for f in run_option_fields(names):
        spec = option_spec(f)
        kwargs: dict = {"dest": f.name, "default": None, "help": help_of(f).replace("%", "%%")}
        if f.type == "list[str]":
            kwargs["action"] = "append"
        else:
            kwargs["type"] = TYPES[f.type]
        if spec.metavar:
            kwargs["metavar"] = spec.metavar
        if spec.choices is not None:
            kwargs["choices"] = spec.choice_names()
        if require and required(f):
            kwargs["required"] = True
        parser.add_argument(spec.flag, **kwargs)


def given_options(args: argparse.Namespace, names: Iterable[str] | None = None) -> dict:
    """The options a user gave (RunOptions fields)."""
    return {
        f.name: getattr(args, f.name)
        for f in run_option_fields(names)
        if getattr(args, f.name, None) is not None
    }


def options_table() -> str:
    """docs/usage.md's table of the run options (test_docs holds the file to it)."""
    rows = ["| option | simulator node parameter | default | what |", "|---|---|---|---|"]
    for f in run_option_fields():
        spec, default = option_spec(f), default_of(f)
        shown = "(required)" if required(f) else f"`{default!r}`"
        flag = f"`{spec.flag} {spec.metavar}`" if spec.metavar else f"`{spec.flag}`"
        rows.append(f"| {flag} | `{f.name}` | {shown} | {spec.text()} |")
    return "\n".join(rows) + "\n"
