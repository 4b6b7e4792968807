"""Reading the project's YAML files (machine parameters, design spaces, study configs, targets)."""

from __future__ import annotations

import contextlib
import dataclasses
import math
from pathlib import Path

import yaml

from xt28_common.errors import InputError
from xt28_common.text_file import read_text


def read_yaml(path: str | Path, what: str = "file", error: type[InputError] = InputError):
    """The document a YAML file holds; `error`, one line naming the file, if it is missing,
    unreadable, not UTF-8 (`text_file`) or not YAML (where the parser stopped, and why)."""
    path = Path(path)
    if not path.exists():
        raise error(f"{path}: no such {what}")
    text = read_text(path, error)
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise error(f"{path}: not valid YAML{where}: {problem}") from None


def read_mapping(
    path: Path, what: str, expected: str, error: type[InputError] = InputError
) -> dict:
    """The mapping a YAML file holds (`read_yaml`); a file whose top level is not one raises
    `error` naming the file (`what`: the kind of file, `expected`: what its top level should
    be)."""
    document = read_yaml(path, what, error)
    if not isinstance(document, dict):
        raise error(f"{path}: expected {expected}")
    return document


def mapping_of(where: str, what: str, value, known: set[str]) -> dict:
    """`value` as a mapping of `known` keys, or an error naming the first unknown one."""
    if not isinstance(value, dict):
        raise InputError(f"{where}: {what} must be a mapping, got {value!r}")
    unknown = sorted(set(value) - known)
    if unknown:
        raise InputError(
            f"{where}: unknown key {unknown[0]!r} in {what} ({', '.join(sorted(known))})"
        )
    return value


def typed_fields(where: str, what: str, value, kind) -> dict:
    """A mapping of `kind`'s dataclass fields, each value of its field's type."""
    types = {f.name: str(f.type) for f in dataclasses.fields(kind)}
    mapping = mapping_of(where, what, value, set(types))
    return {k: typed(where, f"{what}: {k}", v, types[k]) for k, v in mapping.items()}


def typed(where: str, key: str, value, kind: str):
    """`value` as `kind` ('int', 'float', 'str', 'list[str]'), or an error naming the key.
    A number YAML 1.1 left as text ('1e9') counts as the number."""
    if kind == "float" and isinstance(value, str):
        with contextlib.suppress(ValueError):
            value = float(value)
    ok = {
        "int": isinstance(value, int) and not isinstance(value, bool),
        "float": isinstance(value, int | float)
        and not isinstance(value, bool)
        and math.isfinite(value),
        "str": isinstance(value, str),
        "list[str]": isinstance(value, list) and all(isinstance(v, str) for v in value),
    }.get(kind, True)
    if not ok:
        need = {"int": "a whole number", "float": "a finite number", "str": "text",
                "list[str]": "a list of texts"}[kind]  # fmt: skip
        raise InputError(f"{where}: {key} must be {need}, got {value!r}")
    return float(value) if kind == "float" else value
