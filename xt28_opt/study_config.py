"""What a study is: terrains, problems, NSGA-II budget, constraints, bag budget, verification.

Two presets: `quick` (the demo: minutes on two cores, the paper's findings in direction) and
`full` (the paper's scale); or a YAML file with the same keys (see `QUICK`).
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from xt28_metrics.errors import InputError
from xt28_metrics.yaml_file import read_mapping
from xt28_opt.evaluation import ConstraintLimits
from xt28_opt.optimizer import NsgaSettings
from xt28_sim.run_options import RunOptions

PROBLEMS = ("passive", "semi_active_egh", "semi_active_l_egh", "active_egh", "active_l_egh")
SYSTEMS = {  # the paper's Table 1: a system, the fronts it is verified from (first present)
    "passive": ("passive",),
    "semi_active": ("semi_active_l_egh", "semi_active_egh"),
    "active": ("active_l_egh", "active_egh"),
}


@dataclass(frozen=True)
class StudyConfig:
    name: str
    nsga: NsgaSettings
    terrains: dict[str, RunOptions]
    """Terrain name -> the run (its suspension is each problem's)."""
    problems: tuple[str, ...] = PROBLEMS
    limits: ConstraintLimits = field(default_factory=ConstraintLimits)
    bag_budget_gb: float = 2.0
    verify_tire: str = "enveloping"
    design_spaces: str = ""
    """A design-space YAML ('' for the shipped one)."""

    def validated(self) -> StudyConfig:
        self.nsga.validated()
        if not self.terrains:
            raise InputError("a study needs at least one terrain")
        unknown = sorted(set(self.problems) - set(PROBLEMS))
        if unknown:
            raise InputError(f"unknown problem {unknown[0]!r} (one of {', '.join(PROBLEMS)})")
        if not (math.isfinite(self.bag_budget_gb) and self.bag_budget_gb > 0.0):
            raise InputError(f"the bag budget must be positive, got {self.bag_budget_gb} GB")
        if self.verify_tire not in ("point", "enveloping"):
            raise InputError(f"verify_tire must be point or enveloping, got {self.verify_tire!r}")
        for name, options in self.terrains.items():
            try:
                options.checked()
            except InputError as exc:
                raise InputError(f"terrain {name}: {exc}") from None
        return self

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: dict, where: str = "study config") -> StudyConfig:
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise InputError(f"{where}: unknown key {unknown[0]!r} ({', '.join(sorted(known))})")
        try:
            terrains = {
                name: RunOptions(**{"speed_m_s": 0.5, "duration_s": 30.0} | dict(value))
                for name, value in (data.get("terrains") or {}).items()
            }
            config = cls(
                name=str(data.get("name", "study")),
                nsga=NsgaSettings(**(data.get("nsga") or {})),
                terrains=terrains,
                problems=tuple(data.get("problems", PROBLEMS)),
                limits=ConstraintLimits(**(data.get("limits") or {})),
                bag_budget_gb=float(data.get("bag_budget_gb", 2.0)),
                verify_tire=str(data.get("verify_tire", "enveloping")),
                design_spaces=str(data.get("design_spaces", "")),
            )
        except TypeError as exc:
            raise InputError(f"{where}: {exc}") from None
        return config.validated()

    @classmethod
    def from_yaml(cls, path: str | Path) -> StudyConfig:
        path = Path(path)
        data = read_mapping(path, "study config", "a mapping of study settings")
        return cls.from_dict(data, str(path))

    def fingerprint(self) -> str:
        return json.dumps(self.as_dict(), sort_keys=True)


TRACK = {"terrain": "track", "speed_m_s": 0.5, "duration_s": 30.0}
"""The test track at its standard 0.5 m/s: 30 s takes every wheel over every obstacle."""


PRESETS = {  # name: (population, generations, class F seconds, bag budget GB)
    "quick": (8, 4, 12.0, 2.0),
    "full": (40, 25, 40.0, 20.0),
}


def preset(name: str) -> StudyConfig:
    """`quick`: 8 x 4 per problem, class F 12 s; `full`: 40 x 25, class F 40 s.

    Class F at the XT28's 6 km/h starts on 5 m of level ground and fades in over 5 m (the
    simulator's defaults are 10 and 10), so that most of a short run is rough.
    """
    if name not in PRESETS:
        raise InputError(f"unknown study preset {name!r} ({', '.join(PRESETS)})")
    pop_size, n_gen, class_f_s, budget_gb = PRESETS[name]
    class_f = {"terrain": "iso8608", "road_class": "F", "seed": 7, "speed_m_s": 1.667,
               "duration_s": class_f_s, "level_m": 5.0, "fade_m": 5.0}  # fmt: skip
    return StudyConfig.from_dict({
        "name": name,
        "nsga": {"pop_size": pop_size, "n_gen": n_gen, "seed": 1},
        "terrains": {"track": TRACK, "iso8608_F": class_f},
        "bag_budget_gb": budget_gb,
    })  # fmt: skip
