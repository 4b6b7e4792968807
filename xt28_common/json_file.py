"""JSON as xt28 writes it: strict JSON, where a number that is not finite becomes null; and
JSON as xt28 reads it back (`read_json`), with one-line errors.

Python's json module writes NaN and Infinity, which JSON does not have and many readers refuse;
every report, result and table xt28 writes goes through `dumps` instead.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from xt28_common.errors import InputError
from xt28_common.text_file import read_text


def finite_or_none(value: float) -> float | None:
    return value if math.isfinite(value) else None


def plain(value: Any) -> Any:
    """`value` with numpy scalars and arrays as Python values and non-finite floats as None."""
    if isinstance(value, Mapping):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple | np.ndarray):
        return [plain(v) for v in value]
    if isinstance(value, bool | np.bool_):
        return bool(value)
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        return finite_or_none(float(value))
    return value


def non_finite(value: Any, where: str = "") -> list[str]:
    """Dotted keys of the floats in `value` that are not finite (what `dumps` writes as null)."""
    if isinstance(value, Mapping):
        return [k for key, v in value.items() for k in non_finite(v, f"{where}{key}.")]
    if isinstance(value, list | tuple):
        return [k for i, v in enumerate(value) for k in non_finite(v, f"{where}{i}.")]
    if isinstance(value, float | np.floating) and not math.isfinite(value):
        return [where.rstrip(".")]
    return []


def dumps(value: Any, **kwargs: Any) -> str:
    """json.dumps of `plain(value)`; never writes NaN or Infinity."""
    return json.dumps(plain(value), allow_nan=False, **kwargs)


def read_json(path, what: str = "file", error: type[InputError] = InputError) -> Any:
    """The document a JSON file holds; `error`, one line naming the file, if it is missing,
    unreadable, not UTF-8 (`text_file`) or not JSON (where the parser stopped)."""
    text = read_text(path, error)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise error(f"{path}: not a valid {what} (line {exc.lineno}, column {exc.colno}: "
                    f"{exc.msg})") from None  # fmt: skip
