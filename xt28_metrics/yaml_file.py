"""Reading the project's YAML files (machine parameters, design spaces, study configs)."""

from __future__ import annotations

from pathlib import Path

import yaml

from xt28_metrics.errors import InputError


def read_mapping(
    path: Path, what: str, expected: str, error: type[InputError] = InputError
) -> dict:
    """The mapping a YAML file holds; a missing, unreadable or non-mapping file raises `error`
    naming the file (`what`: the kind of file, `expected`: what its top level should be)."""
    try:
        document = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise error(f"{path}: no such {what}") from None
    except (OSError, yaml.YAMLError) as exc:
        raise error(f"{path}: cannot read: {exc}") from None
    if not isinstance(document, dict):
        raise error(f"{path}: expected {expected}")
    return document
