"""Known test problems for the optimiser: pymoo's ZDT1 (Zitzler, Deb and Thiele 2000) as a study
task, so that NSGA-II, checkpoints and the workers are checked on a known Pareto front.

ZDT1 on [0, 1]^n has the front f2 = 1 - sqrt(f1), f1 in [0, 1], with hypervolume 2/3 against the
reference point (1, 1).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from functools import cache

import numpy as np
from pymoo.problems import get_problem

ZDT1_COLUMNS = ("run_id", "problem", "generation", "f1", "f2", "x")
ZDT1_HYPERVOLUME = 2.0 / 3.0


@dataclass(frozen=True)
class PointTask:
    problem: str
    x: tuple[float, ...]

    @property
    def run_id(self) -> str:
        return hashlib.sha1(repr((self.problem, self.x)).encode()).hexdigest()[:12]


@cache
def _zdt1(n_var: int):
    return get_problem("zdt1", n_var=n_var)


def zdt1_row(task: PointTask) -> dict:
    f1, f2 = (float(v) for v in _zdt1(len(task.x)).evaluate(np.array([task.x]))[0])
    return {
        "run_id": task.run_id,
        "problem": task.problem,
        "f1": f1,
        "f2": f2,
        "x": repr(list(task.x)),
    }


def zdt1_front(n: int = 1000) -> np.ndarray:
    """n points of ZDT1's Pareto front, evenly in f1 (pymoo caches a front whatever its size:
    not used here)."""
    return _zdt1(2).pareto_front(n_pareto_points=n, use_cache=False, set_cache=False)
