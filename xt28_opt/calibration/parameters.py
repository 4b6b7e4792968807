"""The parameters a calibration fits: a path, its bounds and where it starts.

A path names either a machine parameter of the parameter file (`tire.vertical_stiffness_n_per_m`,
one element of a vector: `sensors.seat_position_m[2]`; the tyre's and the drive's parameters are
in the same file, groups `tire`, `drive`, `hub_motor`) or a number of the terrain a run is on
(`terrain.obstacle_height_scale`: a run option its terrain reads, `RunOptions.terrain_reads`).
A fit works in unit coordinates, 0 at the lower bound and 1 at the upper.
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass

from xt28_common.errors import InputError
from xt28_common.ranges import Range, range_of
from xt28_sim.model.params import MachineParams, schema_fields
from xt28_sim.run.options import RunOptions

TERRAIN = "terrain."
_ELEMENT = re.compile(r"^(?P<key>[a-z_]+\.[a-z0-9_]+)(\[(?P<index>\d+)\])?$")


@dataclass(frozen=True)
class FitParameter:
    """One fitted value: its path, bounds (in its own unit) and starting value."""

    path: str
    low: float
    high: float
    start: float

    def unit(self, value: float) -> float:
        return (value - self.low) / (self.high - self.low)

    def value(self, unit: float) -> float:
        return self.low + unit * (self.high - self.low)

    @property
    def is_terrain(self) -> bool:
        return self.path.startswith(TERRAIN)


def parse_fit(text: str) -> tuple[str, float, float]:
    """'tire.vertical_stiffness_n_per_m=4e5:1e6' -> (path, 4e5, 1e6)."""
    path, sep, bounds = text.partition("=")
    low, colon, high = bounds.partition(":")
    try:
        lo, hi = float(low), float(high)
    except ValueError:
        lo = hi = math.nan
    if not (sep and colon and path.strip()) or not (math.isfinite(lo) and math.isfinite(hi)):
        raise InputError(f"--fit {text!r} must look like PATH=LOW:HIGH (numbers)")
    if not lo < hi:
        raise InputError(f"--fit {text!r}: the lower bound must be below the upper")
    return path.strip(), lo, hi


def fit_parameters(
    specs: list[tuple[str, float, float]], params: MachineParams, options: list[RunOptions]
) -> list[FitParameter]:
    """The fitted parameters, each checked: a known path, bounds inside the parameter's own
    range, and its starting value (the machine file's, the runs' terrain option) inside them."""
    out: list[FitParameter] = []
    for path, low, high in specs:
        if any(p.path == path for p in out):
            raise InputError(f"--fit {path}: given twice")
        start = start_value(path, params, options)
        allowed = allowed_range(path)
        if allowed is not None and not (allowed[0] <= low and high <= allowed[1]):
            raise InputError(
                f"--fit {path}={low:g}:{high:g}: the bounds leave the parameter's range "
                f"[{allowed[0]:g}, {allowed[1]:g}]"
            )
        if not low <= start <= high:
            raise InputError(
                f"--fit {path}={low:g}:{high:g}: the bounds exclude its starting value {start:g}"
            )
        out.append(FitParameter(path, low, high, start))
    return out


def start_value(path: str, params: MachineParams, options: list[RunOptions]) -> float:
    """Where a path starts: the machine file's value, or the runs' terrain option (the same in
    every run, and an option each run's terrain reads)."""
    if path.startswith(TERRAIN):
        name = path[len(TERRAIN) :]
        numeric = {f.name for f in dataclasses.fields(RunOptions) if f.type == "float"}
        for run in options:
            reads = run.terrain_reads
            if name not in reads or name not in numeric:
                where = "a measured profile" if run.profile else f"the {run.terrain} terrain"
                known = ", ".join(TERRAIN + n for n in reads if n in numeric) or "none"
                raise InputError(f"--fit {path}: not a number of {where} (its numbers: {known})")
        values = {getattr(run, name) for run in options}
        if len(values) > 1:
            raise InputError(f"--fit {path}: the runs start from different values {values}")
        return float(values.pop())
    match = _ELEMENT.match(path)
    flat = params.flat()
    if match is None or match["key"] not in flat:
        raise InputError(f"--fit {path}: unknown parameter (see the machine file's groups)")
    value = flat[match["key"]]
    if isinstance(value, list) != (match["index"] is not None):
        shape = f"a vector of {len(value)}: name one as {match['key']}[i]" if isinstance(
            value, list) else "a single number"  # fmt: skip
        raise InputError(f"--fit {path}: {match['key']} is {shape}")
    if isinstance(value, list):
        index = int(match["index"])
        if index >= len(value):
            raise InputError(f"--fit {path}: {match['key']} has {len(value)} elements")
        value = value[index]
    if _range(match["key"]).integer:
        raise InputError(f"--fit {path}: a whole number cannot be fitted")
    return float(value)


def allowed_range(path: str) -> tuple[float, float] | None:
    """A machine parameter's own range (`ranges.Range`), None for a terrain's number (its
    builder checks it)."""
    if path.startswith(TERRAIN):
        return None
    limits = _range(_ELEMENT.match(path)["key"])
    return (limits.low, limits.high)


def _range(key: str) -> Range:
    return range_of(schema_fields()[key])


def machine_values(
    fitted: list[FitParameter], values: list[float], params: MachineParams
) -> dict[str, float | list[float]]:
    """The fitted machine values by parameter-file key (a vector whole, its other elements from
    `params`)."""
    out: dict[str, float | list[float]] = {}
    flat = params.flat()
    for p, v in zip(fitted, values, strict=True):
        if p.is_terrain:
            continue
        match = _ELEMENT.match(p.path)
        if match["index"] is None:
            out[p.path] = float(v)
        else:
            vector = out.setdefault(match["key"], list(flat[match["key"]]))
            vector[int(match["index"])] = float(v)
    return out


def terrain_values(fitted: list[FitParameter], values: list[float]) -> dict[str, float]:
    """The fitted terrain numbers by run option."""
    return {p.path[len(TERRAIN) :]: float(v) for p, v in zip(fitted, values, strict=True)
            if p.is_terrain}  # fmt: skip


def applied(
    fitted: list[FitParameter], values: list[float], params: MachineParams, options: RunOptions
) -> RunOptions:
    """A run's options with the fitted values: machine values as overrides, terrain values as
    its options."""
    overrides = dict(o.split("=", 1) for o in options.overrides)
    overrides |= {k: repr(v) for k, v in machine_values(fitted, values, params).items()}
    return dataclasses.replace(options, overrides=[f"{k}={v}" for k, v in overrides.items()],
                               **terrain_values(fitted, values))  # fmt: skip
