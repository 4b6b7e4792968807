"""Ranges of numeric settings: the one schema that validation and ROS parameter descriptors share.

A dataclass field made with `ranged` carries a `Range`: inclusive physical bounds, the size of a
vector (None: a number), whether it is a whole number, and what it is. `Range.check` validates a
value with an error that names the setting; the nodes build their parameter descriptors from the
same `Range` (`xt28_common.ros.parameters.descriptor_of`), so what a node advertises and what it
accepts cannot disagree. Machine parameters, controller gains, sensor faults, the controller
node's own settings, NSGA-II's settings and a study's constraint limits are declared this way.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from xt28_common.errors import InputError


@dataclass(frozen=True)
class Range:
    low: float
    high: float
    doc: str = ""
    """What the value is, with its unit (a parameter descriptor's description)."""
    size: int | None = None
    """Length of a vector value; None for a number (or a vector of min_size or more)."""
    integer: bool = False
    min_size: int | None = None
    """A vector of any length from min_size (the machine's axles: as many as its file lists)."""

    @property
    def vector(self) -> bool:
        return self.size is not None or self.min_size is not None

    def check(self, name: str, value: Any, error: type[InputError] = InputError) -> Any:
        """The value as float (int if whole), or a tuple of them for a vector; `error` naming
        `name` if it is of the wrong shape, not numeric, not finite, not whole or out of range.
        Numbers written as strings (YAML 1.1 reads 8e5 as one) are read."""
        vector = isinstance(value, list | tuple)
        items = value if vector else [value]
        if (
            self.vector != vector
            or (self.size is not None and len(items) != self.size)
            or (self.min_size is not None and len(items) < self.min_size)
        ):
            raise error(f"{name} must be {self._shape()}, got {value!r}")
        numbers = [self._number(name, item, error) for item in items]
        return tuple(numbers) if self.vector else numbers[0]

    def _shape(self) -> str:
        if self.size is not None:
            return f"a list of {self.size} numbers"
        return "a number" if self.min_size is None else f"a list of {self.min_size} or more numbers"

    def _number(self, name: str, item: Any, error: type[InputError]) -> float | int:
        if isinstance(item, str):
            with contextlib.suppress(ValueError):
                item = float(item)
        if isinstance(item, bool) or not isinstance(item, int | float):
            raise error(f"{name} must be numeric, got {item!r}")
        if not math.isfinite(item):
            raise error(f"{name} must be finite, got {item!r}")
        if self.integer and item != int(item):
            raise error(f"{name} must be a whole number, got {item!r}")
        if not self.low <= item <= self.high:
            low, high = (int(v) if self.integer else f"{v:g}" for v in (self.low, self.high))
            raise error(f"{name} = {item!r} is outside [{low}, {high}]")
        return int(item) if self.integer else float(item)


def ranged(
    low: float,
    high: float,
    doc: str = "",
    *,
    default: Any = dataclasses.MISSING,
    size: int | None = None,
    integer: bool = False,
    min_size: int | None = None,
) -> Any:
    """A dataclass field whose values must lie in [low, high] (see `Range`)."""
    return dataclasses.field(
        default=default, metadata={"range": Range(low, high, doc, size, integer, min_size)}
    )


def range_of(f: dataclasses.Field) -> Range | None:
    """The range a field was declared with (None: not a ranged field)."""
    return f.metadata.get("range")


def check_fields(
    instance: Any, prefix: str, error: type[InputError] = InputError
) -> dict[str, Any]:
    """Check every ranged field of a dataclass instance (errors name `prefix` + the field); the
    checked values by field name (whole numbers as int)."""
    checked = {}
    for f in dataclasses.fields(instance):
        limits = range_of(f)
        if limits is not None:
            checked[f.name] = limits.check(f"{prefix}{f.name}", getattr(instance, f.name), error)
    return checked
