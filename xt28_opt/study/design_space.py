"""Design spaces: what the optimiser may change in each suspension, with bounds and units.

Read from a YAML file (the shipped one: `xt28_opt/study/data/design_spaces.yaml`). Each variable
targets a machine parameter (`group.name`, SI units as in xt28.yaml) or a controller gain
(`gains.name`), within bounds; `scale: log` variables are searched as log10 of the value, so the
optimiser sees a box of unit-free coordinates and `values(x)` turns a point back into SI values.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from xt28_common.errors import InputError
from xt28_common.ranges import range_of
from xt28_common.yaml_file import read_mapping
from xt28_control.gains import DEFAULT_GAINS, ControlGains
from xt28_sim.model.params import MachineParams, load_params

SHIPPED = Path(__file__).with_name("data") / "design_spaces.yaml"
GAIN_FIELDS = {f.name: f for f in dataclasses.fields(ControlGains)}


class DesignSpaceError(InputError):
    """A design-space file or entry that cannot be used."""


@dataclass(frozen=True)
class DesignVariable:
    target: str
    """`group.name` of a machine parameter or `gains.name` of a controller gain."""
    low: float
    high: float
    """Bounds in the target's SI unit."""
    log: bool = False

    @property
    def bounds(self) -> tuple[float, float]:
        """Bounds of the optimiser's coordinate (log10 of the value for log variables)."""
        return (math.log10(self.low), math.log10(self.high)) if self.log else (self.low, self.high)

    def value(self, coordinate: float) -> float:
        return 10.0**coordinate if self.log else float(coordinate)


@dataclass(frozen=True)
class DesignSpace:
    name: str
    suspension: str
    strategy: str
    """'none' (passive) or an xt28_control strategy."""
    variables: tuple[DesignVariable, ...]

    @property
    def names(self) -> list[str]:
        return [v.target for v in self.variables]

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        low, high = zip(*(v.bounds for v in self.variables), strict=True)
        return np.array(low), np.array(high)

    def values(self, x) -> dict[str, float]:
        """Target -> SI value of a point of the optimiser's box."""
        if len(x) != len(self.variables):
            raise DesignSpaceError(f"{self.name}: {len(self.variables)} values, got {len(x)}")
        return {v.target: v.value(c) for v, c in zip(self.variables, x, strict=True)}

    def apply(
        self, values: dict[str, float], params: MachineParams
    ) -> tuple[MachineParams, ControlGains]:
        """The machine parameters and controller gains of a design (others as shipped)."""
        machine = {k: v for k, v in values.items() if not k.startswith("gains.")}
        gains = {k.removeprefix("gains."): v for k, v in values.items() if k.startswith("gains.")}
        return params.replace(**machine), DEFAULT_GAINS.replace(**gains)


def _flatten(entries) -> list:
    flat = []
    for entry in entries or []:
        flat.extend(_flatten(entry) if isinstance(entry, list) else [entry])
    return flat


def load_design_spaces(path: str | Path | None = None) -> dict[str, DesignSpace]:
    """Every design space of a file, checked against the machine parameters and gain ranges."""
    path = Path(path) if path is not None else SHIPPED
    expected = "design spaces by name at the top level"
    document = read_mapping(path, "design-space file", expected, DesignSpaceError)
    if not document:
        raise DesignSpaceError(f"{path}: expected {expected}")
    machine = load_params().flat()
    spaces = {}
    for name, entry in document.items():
        where = f"{path}: {name}"
        if not isinstance(entry, dict) or not {"suspension", "strategy", "variables"} <= set(entry):
            raise DesignSpaceError(f"{where}: needs suspension, strategy and variables")
        variables = []
        for item in _flatten(entry["variables"]):
            variables.append(_variable(item, machine, where))
        if not variables:
            raise DesignSpaceError(f"{where}: no variables")
        targets = [v.target for v in variables]
        if len(set(targets)) != len(targets):
            raise DesignSpaceError(f"{where}: a target appears twice")
        spaces[name] = DesignSpace(name, entry["suspension"], entry["strategy"], tuple(variables))
    return spaces


def _variable(item, machine: dict, where: str) -> DesignVariable:
    if not isinstance(item, dict) or not {"target", "low", "high"} <= set(item):
        raise DesignSpaceError(f"{where}: a variable needs target, low and high, got {item!r}")
    target = str(item["target"])
    try:
        low, high = float(item["low"]), float(item["high"])
    except (TypeError, ValueError):
        raise DesignSpaceError(f"{where}: {target}: bounds must be numbers") from None
    log = item.get("scale", "linear") == "log"
    if item.get("scale", "linear") not in ("linear", "log"):
        raise DesignSpaceError(f"{where}: {target}: scale must be linear or log")
    if not (math.isfinite(low) and math.isfinite(high) and low < high):
        raise DesignSpaceError(f"{where}: {target}: needs finite low < high, got {low}, {high}")
    if log and low <= 0.0:
        raise DesignSpaceError(f"{where}: {target}: a log scale needs low > 0")
    if target.startswith("gains."):
        field = GAIN_FIELDS.get(target.removeprefix("gains."))
        if field is None:
            raise DesignSpaceError(f"{where}: no controller gain {target!r}")
        own = range_of(field)
        if low < own.low or high > own.high:
            raise DesignSpaceError(f"{where}: {target}: bounds outside the gain's own range")
    elif target not in machine:
        raise DesignSpaceError(f"{where}: no machine parameter {target!r}")
    return DesignVariable(target, low, high, log)
