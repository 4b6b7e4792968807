"""Where evaluations run: in this process, on local worker processes, or on a Dask cluster.

Dispatch goes through pymoo's parallelisation classes (`StarmapParallelization` over a process
pool, `DaskParallelization` over a Dask client), extended so that each result is reported the
moment it completes, which is when the study table gets its row.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from collections.abc import Callable, Sequence
from typing import Any

from pymoo.parallelization import DaskParallelization, StarmapParallelization

from xt28_metrics.errors import InputError

OnResult = Callable[[int, Any], None]


def _worker_set_up() -> None:
    """One BLAS thread each, so N workers use N cores; Ctrl-C is the parent's to handle (it
    stops the workers), not a traceback in every worker."""
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class _StreamingDask(DaskParallelization):
    """pymoo's Dask dispatch, results taken as they complete."""

    def __init__(self, client, on_result: OnResult) -> None:
        super().__init__(client)
        self.on_result = on_result

    def __call__(self, f, xs):
        from distributed import as_completed

        futures = {self.client.submit(f, x, pure=False): i for i, x in enumerate(xs)}
        results = [None] * len(futures)
        for future in as_completed(futures):
            i = futures[future]
            results[i] = future.result()
            self.on_result(i, results[i])
        return results


def usable_cores() -> int:
    """Cores this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


class Evaluator:
    """Maps a task function over tasks; `close()` (or `with`) releases workers and clients."""

    def __init__(
        self,
        workers: int = 1,
        dask_address: str | None = None,
        note: Callable[[str], None] = lambda text: None,
    ) -> None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise InputError(f"--workers must be a whole number of at least 1, got {workers!r}")
        cores = usable_cores()
        if workers > cores and not dask_address:
            note(f"--workers {workers}: capped at this machine's {cores} cores (each "
                 f"simulation uses one; more processes would only share them)")  # fmt: skip
            workers = cores
        self.workers, self.dask_address = workers, dask_address
        self._pool = None
        self._client = None
        if dask_address:
            try:
                from distributed import Client

                self._client = Client(dask_address, timeout=30)
            except (OSError, TimeoutError, ValueError) as exc:
                raise InputError(f"cannot reach the Dask scheduler {dask_address}: {exc}") from None
        elif workers > 1:
            context = multiprocessing.get_context("spawn")  # no inherited simulator state
            self._pool = context.Pool(workers, initializer=_worker_set_up)

    @property
    def where(self) -> str:
        if self._client is not None:
            return f"Dask cluster {self.dask_address}"
        return f"{self.workers} local worker processes" if self._pool else "this process"

    def map(self, f: Callable, tasks: Sequence, on_result: OnResult) -> list:
        """f(task) for every task, in order; `on_result(i, result)` as each completes."""
        if self._client is not None:
            return _StreamingDask(self._client, on_result)(f, list(tasks))
        if self._pool is not None:
            return StarmapParallelization(self._streaming_starmap(on_result))(f, list(tasks))
        results = []
        for i, task in enumerate(tasks):
            results.append(f(task))
            on_result(i, results[-1])
        return results

    def _streaming_starmap(self, on_result: OnResult):
        def starmap(f, arguments):
            jobs = [(f, i, args[0]) for i, args in enumerate(arguments)]
            results = [None] * len(jobs)
            for i, result in self._pool.imap_unordered(_star, jobs):
                results[i] = result
                on_result(i, result)
            return results

        return starmap

    def close(self, abort: bool = False) -> None:
        """Release the workers; `abort` stops them mid-task (an interrupted study)."""
        if self._pool is not None:
            if abort:
                self._pool.terminate()
            else:
                self._pool.close()
            self._pool.join()
            self._pool = None
        if self._client is not None:
            self._client.close()
            self._client = None

    def __enter__(self) -> Evaluator:
        return self

    def __exit__(self, kind, value, traceback) -> None:
        self.close(abort=kind is not None)


def _star(job: tuple) -> tuple[int, Any]:
    """(index, f(task)) of a job (f, index, task): results find their place when unordered."""
    f, index, task = job
    return index, f(task)
