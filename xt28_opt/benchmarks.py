"""Known test problems for the optimiser: ZDT1 (Zitzler, Deb and Thiele 2000).

ZDT1 on [0, 1]^n: f1 = x1, g = 1 + 9 (x2 + ... + xn) / (n - 1), f2 = g (1 - sqrt(f1 / g)); its
Pareto front is f2 = 1 - sqrt(f1) for f1 in [0, 1] (g = 1), with hypervolume 2/3 against the
reference point (1, 1).
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass

import numpy as np

ZDT1_COLUMNS = ("run_id", "problem", "generation", "f1", "f2", "x")
ZDT1_HYPERVOLUME = 2.0 / 3.0


@dataclass(frozen=True)
class PointTask:
    problem: str
    x: tuple[float, ...]

    @property
    def run_id(self) -> str:
        return hashlib.sha1(repr((self.problem, self.x)).encode()).hexdigest()[:12]


def zdt1(x) -> tuple[float, float]:
    f1 = float(x[0])
    g = 1.0 + 9.0 * math.fsum(x[1:]) / (len(x) - 1)
    return f1, g * (1.0 - math.sqrt(f1 / g))


def zdt1_row(task: PointTask) -> dict:
    f1, f2 = zdt1(task.x)
    return {
        "run_id": task.run_id,
        "problem": task.problem,
        "f1": f1,
        "f2": f2,
        "x": repr(list(task.x)),
    }


def zdt1_front(n: int = 1000) -> np.ndarray:
    f1 = np.linspace(0.0, 1.0, n)
    return np.column_stack([f1, 1.0 - np.sqrt(f1)])
