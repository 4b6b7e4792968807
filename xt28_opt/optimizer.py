"""NSGA-II (pymoo) over a design box, one generation at a time, with nothing lost on a kill.

The algorithm asks for a generation, the evaluator runs it (each evaluation a table row as it
completes), the algorithm is told the objectives and constraints, the front's hypervolume is
taken, and the algorithm's state (population, counters, random state) is saved as data, the
generation's checkpoint (`checkpoint`: no pickle, so a checkpoint cannot run code).
A resumed optimisation loads the checkpoint and finds the evaluations of the interrupted
generation in the table, so with the same seed it ends with the population of an uninterrupted
one. Problem (what a point means: the tasks), Algorithm (pymoo's NSGA2) and Termination (a
number of generations) stay apart, as in pymoo.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.problem import Problem
from pymoo.indicators.hv import HV

from xt28_common.errors import InputError
from xt28_common.ranges import check_fields, ranged
from xt28_opt import checkpoint as checkpoints
from xt28_opt.evaluators import Evaluator
from xt28_opt.study_table import StudyTable


@dataclass(frozen=True)
class NsgaSettings:
    pop_size: int = ranged(4, 100_000, "designs per generation", default=40, integer=True)
    n_gen: int = ranged(1, 100_000, "generations", default=25, integer=True)
    seed: int = ranged(0, 2**32 - 1, "seed of the algorithm", default=1, integer=True)

    def validated(self) -> NsgaSettings:
        return dataclasses.replace(self, **check_fields(self, "NSGA-II "))


@dataclass
class Progress:
    problem: str
    generation: int
    n_gen: int
    evaluations: int
    """Evaluations of this generation done so far."""
    pop_size: int
    hypervolume: float | None = None
    """Of the front after the generation (None while it runs)."""
    front: np.ndarray | None = None


@dataclass
class OptimizationResult:
    name: str
    front: list[dict]
    """Table rows of the feasible non-dominated designs of the final population."""
    history: list[dict] = field(default_factory=list)
    """Per generation: generation, evaluations (cumulative), hypervolume."""


class Optimization:
    """One NSGA-II optimisation of one problem, stored in a study table and a checkpoint."""

    def __init__(
        self,
        name: str,
        bounds: tuple[np.ndarray, np.ndarray],
        tasks_for: Callable[[np.ndarray], Sequence],
        worker: Callable,
        objectives: Sequence[str],
        constraints: Sequence[str],
        table: StudyTable,
        checkpoint: Path,
        settings: NsgaSettings,
        reference_point: Sequence[float],
        progress: Callable[[Progress], None] | None = None,
    ) -> None:
        self.name, self.worker, self.table = name, worker, table
        self.tasks_for = tasks_for
        self.objectives, self.constraints = tuple(objectives), tuple(constraints)
        self.checkpoint, self.settings = Path(checkpoint), settings.validated()
        self.reference_point = np.asarray(reference_point, dtype=float)
        self.progress = progress or (lambda p: None)
        xl, xu = (np.asarray(b, dtype=float) for b in bounds)
        self.problem = Problem(
            n_var=len(xl),
            n_obj=len(self.objectives),
            n_ieq_constr=len(self.constraints),
            xl=xl,
            xu=xu,
        )
        self.fingerprint = {
            "settings": asdict(settings),
            "xl": xl.tolist(),
            "xu": xu.tolist(),
            "objectives": self.objectives,
            "constraints": self.constraints,
        }

    # -- checkpoints --------------------------------------------------------------------------

    def _algorithm(self):
        algorithm = NSGA2(pop_size=self.settings.pop_size, eliminate_duplicates=True)
        algorithm.setup(
            self.problem, termination=("n_gen", self.settings.n_gen), seed=self.settings.seed
        )
        return algorithm

    def check_checkpoint(self) -> None:
        """Refuse a checkpoint this optimisation cannot resume from (before anything runs)."""
        if self.checkpoint.is_file():
            checkpoints.restore(self.checkpoint, self._algorithm(), self.problem)
            meta, _ = checkpoints.load(self.checkpoint)
            if meta["fingerprint"] != json_plain(self.fingerprint):
                raise InputError(
                    f"{self.checkpoint}: made with other settings, bounds or "
                    f"objectives than these; not resumed"
                )

    def _start(self, resume: bool):
        algorithm = self._algorithm()
        if not self.checkpoint.is_file():
            return algorithm, []
        if not resume:
            raise InputError(
                f"{self.checkpoint} exists: resume it (--resume) or start anew elsewhere"
            )
        self.check_checkpoint()
        return algorithm, checkpoints.restore(self.checkpoint, algorithm, self.problem)

    def _save(self, algorithm, history: list[dict]) -> None:
        checkpoints.save(self.checkpoint, algorithm, json_plain(self.fingerprint), history)

    # -- the loop -----------------------------------------------------------------------------

    def run(self, evaluator: Evaluator, resume: bool = False) -> OptimizationResult:
        algorithm, history = self._start(resume)
        done = {row["run_id"]: row for row in self.table.rows if row["problem"] == self.name}
        n_gen, pop_size = self.settings.n_gen, self.settings.pop_size
        while algorithm.has_next():
            generation = len(history) + 1
            population = algorithm.ask()
            tasks = list(self.tasks_for(population.get("X")))
            todo = [t for t in tasks if t.run_id not in done]
            count, size = [len(tasks) - len(todo)], len(tasks)

            def record(_: int, row: dict, generation=generation, count=count, size=size):
                row["generation"] = generation
                self.table.append(row)
                done[row["run_id"]] = row
                count[0] += 1
                self.progress(Progress(self.name, generation, n_gen, count[0], size))

            evaluator.map(self.worker, todo, record)
            rows = [done[t.run_id] for t in tasks]
            population.set("F", self._matrix(rows, self.objectives))
            if self.constraints:
                population.set("G", self._matrix(rows, self.constraints))
            algorithm.tell(infills=population)
            front = self._front(algorithm)
            hypervolume = self.hypervolume(front)
            evaluations = (history[-1]["evaluations"] if history else 0) + len(tasks)
            history.append(
                {"generation": generation, "evaluations": evaluations, "hypervolume": hypervolume}
            )
            self._save(algorithm, history)
            self.progress(
                Progress(self.name, generation, n_gen, len(tasks), pop_size, hypervolume, front)
            )
        final = self._final_rows(algorithm, done)
        return OptimizationResult(self.name, final, history)

    @staticmethod
    def _matrix(rows: list[dict], keys: Sequence[str]) -> np.ndarray:
        return np.array([[float(row[k]) for k in keys] for row in rows], dtype=float)

    def _front(self, algorithm) -> np.ndarray:
        opt = algorithm.opt
        if opt is None or len(opt) == 0:
            return np.empty((0, len(self.objectives)))
        return opt.get("F")[self._feasible(opt)]

    @staticmethod
    def _feasible(population) -> np.ndarray:
        return population.get("CV").ravel() <= 0.0

    def hypervolume(self, front: np.ndarray) -> float:
        """Of the front against the reference point (0 when nothing feasible dominates it)."""
        inside = front[np.all(front < self.reference_point, axis=1)] if len(front) else front
        return float(HV(ref_point=self.reference_point)(inside)) if len(inside) else 0.0

    def _final_rows(self, algorithm, done: dict) -> list[dict]:
        opt = algorithm.opt
        if opt is None:
            return []
        tasks = list(self.tasks_for(opt.get("X")))
        feasible = self._feasible(opt)
        return [done[t.run_id] for t, ok in zip(tasks, feasible, strict=True) if ok]


def json_plain(value):
    """`value` as it comes back from JSON (tuples become lists), for comparisons."""
    return json.loads(json.dumps(value))
