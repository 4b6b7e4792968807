"""An NSGA-II optimisation between two generations, as data: what a resumed one is rebuilt from.

A checkpoint is an .npz file (numpy arrays only, read with `allow_pickle=False`, so loading one
runs no code whatever it holds): the population's design points, objectives, constraints and
violations, each individual's pymoo data (rank, crowding distance, generation), the generation
counter, the evaluation count and the random generator's state, with the run's fingerprint and
hypervolume history as JSON text. `restore` builds a fresh pymoo algorithm and sets that state, so
the resumed optimisation asks for exactly the designs the uninterrupted one would have (the
crowding distance of a design at a front's end is infinite: JSON's `Infinity`, read by Python's
json module, which builds numbers only). A file
that is not such a checkpoint, was cut short or was changed so that it no longer fits the
problem (shape, bounds, values) is refused with the reason, before anything runs.
"""

from __future__ import annotations

import json
import os
import time
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
from pymoo.core.individual import Individual
from pymoo.core.population import Population

from xt28_common.errors import InputError

FORMAT = "xt28 NSGA-II checkpoint"
VERSION = 1
ARRAYS = ("X", "F", "G", "H")


class CheckpointError(InputError):
    """A checkpoint that cannot be resumed from."""


def save(path: Path, algorithm, fingerprint: dict, history: list[dict]) -> None:
    """Write the algorithm's state after a generation (atomically: a kill leaves the old or the
    new checkpoint)."""
    pop = list(algorithm.pop)
    arrays = {key: np.array([getattr(ind, f"_{key}") for ind in pop], dtype=float)
              for key in ARRAYS}  # fmt: skip
    arrays["CV"] = np.array([np.nan if ind._CV is None else float(ind._CV[0]) for ind in pop])
    meta = {
        "format": FORMAT,
        "version": VERSION,
        "fingerprint": fingerprint,
        "history": history,
        "n_iter": int(algorithm.n_iter),
        "n_eval": int(algorithm.evaluator.n_eval),
        "random_state": algorithm.random_state.bit_generator.state,
        "evaluated": [sorted(ind.evaluated) for ind in pop],
        "data": [{k: _scalar(v) for k, v in ind.data.items()} for ind in pop],
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_suffix(".partial")
    with partial.open("wb") as stream:
        np.savez(stream, meta=np.array(json.dumps(meta)), **arrays)
    os.replace(partial, path)


def load(path: Path) -> tuple[dict, dict[str, np.ndarray]]:
    """The checkpoint's metadata and arrays, or CheckpointError saying why not."""
    try:
        with np.load(path, allow_pickle=False) as archive:
            arrays = {key: archive[key] for key in archive.files}
        meta = json.loads(str(arrays.pop("meta")))
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, json.JSONDecodeError,
            TypeError) as exc:  # fmt: skip
        raise CheckpointError(f"{path}: not a readable checkpoint ({_reason(exc)})") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise CheckpointError(f"{path}: not an xt28 checkpoint")
    if meta.get("version") != VERSION:
        raise CheckpointError(f"{path}: checkpoint version {meta.get('version')}, not {VERSION}")
    return meta, arrays


def restore(path: Path, algorithm, problem) -> list[dict]:
    """Set a set-up (fresh) pymoo algorithm to the state saved in `path`; the history."""
    meta, arrays = load(path)
    try:
        individuals = _individuals(meta, arrays, problem)
        algorithm.random_state.bit_generator.state = meta["random_state"]
        n_iter, n_eval = int(meta["n_iter"]), int(meta["n_eval"])
        if n_iter < 2 or n_eval < 0:
            raise ValueError(f"generation counter {n_iter}, evaluations {n_eval}")
        history = list(meta["history"])
    except (KeyError, TypeError, ValueError, IndexError) as exc:
        raise CheckpointError(f"{path}: damaged or changed checkpoint ({_reason(exc)})") from None
    algorithm.pop = Population.create(*individuals)
    algorithm.is_initialized = True
    algorithm.start_time = time.time()
    algorithm.evaluator.n_eval = n_eval
    algorithm.n_iter = n_iter - 1  # as the last generation left it: optimum, then termination
    algorithm._set_optimum()
    algorithm.termination.update(algorithm)
    algorithm.n_iter = n_iter
    return history


def _individuals(meta: dict, arrays: dict[str, np.ndarray], problem) -> list[Individual]:
    x, f, g, h, cv = (arrays[k] for k in (*ARRAYS, "CV"))
    n = x.shape[0]
    shapes = {"X": (n, problem.n_var), "F": (n, problem.n_obj), "G": (n, problem.n_ieq_constr),
              "CV": (n,)}  # fmt: skip
    for key, shape in shapes.items():
        if arrays[key].shape != shape:
            raise ValueError(f"{key} has shape {arrays[key].shape}, the problem needs {shape}")
    if n == 0 or h.shape[0] != n:
        raise ValueError("no population")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(f)) and np.all(np.isfinite(g))):
        raise ValueError("values that are not finite")
    if np.any(x < problem.xl) or np.any(x > problem.xu):
        raise ValueError("design points outside the design space")
    evaluated, data = meta["evaluated"], meta["data"]
    if len(evaluated) != n or len(data) != n or not all(isinstance(d, dict) for d in data):
        raise ValueError("individual data do not match the population")
    if not all(isinstance(v, int | float) for d in data for v in d.values()):
        raise ValueError("individual data that are not numbers")
    individuals = []
    for i in range(n):
        ind = Individual()
        ind._X, ind._F, ind._G, ind._H = x[i].copy(), f[i].copy(), g[i].copy(), h[i].copy()
        ind._CV = None if np.isnan(cv[i]) else np.array([cv[i]])
        ind.evaluated = {str(k) for k in evaluated[i]}
        ind.data = dict(data[i])
        individuals.append(ind)
    return individuals


def _scalar(value) -> int | float:
    """pymoo's per-individual data (rank, crowding, generation) as a JSON number."""
    value = value.item() if isinstance(value, np.generic) else value
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise TypeError(f"individual data {value!r} is not a number: cannot checkpoint it")
    return value


def _reason(exc: Exception) -> str:
    text: Any = str(exc).splitlines()[0] if str(exc) else ""
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__
