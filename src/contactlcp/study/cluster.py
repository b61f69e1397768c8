"""Running a study on Dask distributed (issue 15): the work units of
:func:`~contactlcp.study.runner.run_study` as tasks of a cluster.

* :func:`connect` gives a ``distributed.Client``: by default on a ``LocalCluster`` of one
  single-threaded worker process per core, started here and stopped on leaving; with
  ``scheduler="tcp://HOST:8786"`` on an existing cluster. The workers of a remote cluster
  must be able to import ``contactlcp`` and read the model's files (a mesh named in the
  model file) at the same path: the path of the model file is sent, not its files.
* :class:`DaskMap` is the ``map`` of ``run_study``: every work unit (a group of cases
  that share one prepared model, cut into chunks of :func:`chunk_size` cases so that one
  big group uses every worker) is one task, ``client.map(..., pure=False, retries=1)``.
  Dask reschedules the tasks of a lost worker; a task that raised is run once more; a
  task that still fails becomes a row per case with status ``"failed"`` and the error
  (:func:`~contactlcp.study.runner.failed_rows`). The results are gathered as they
  complete; ``run_study`` puts the rows back in case order.

``distributed`` is imported here only, when a study runs on a cluster: ``import
contactlcp`` does not load it.
"""

from __future__ import annotations

import math
import os
from contextlib import contextmanager

from contactlcp.errors import ModelError
from contactlcp.study.runner import failed_rows

__all__ = ["connect", "DaskMap", "chunk_size", "TASKS_PER_WORKER"]

#: work units per worker thread: enough to even out cases of unequal cost, few enough
#: that a chunk's one preparation (factorization, R) is shared by many cases
TASKS_PER_WORKER = 2


def chunk_size(n_cases: int, n_threads: int, per_thread: int = TASKS_PER_WORKER) -> int:
    """Cases per work unit: ``ceil(n_cases / (per_thread * n_threads))``, at least 1."""
    return max(1, math.ceil(n_cases / max(1, per_thread * n_threads)))


@contextmanager
def connect(scheduler: str | None = None, workers: int | None = None):
    """A ``distributed.Client``: on the cluster at ``scheduler`` (left running on exit),
    or on a new ``LocalCluster`` of ``workers`` processes (default: one per core) with one
    thread each, closed on exit."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            client = Client(scheduler)
        except OSError as e:            # no scheduler there: the address is the input
            raise ModelError(f"--scheduler {scheduler}: cannot connect ({e}); start one "
                             "with `dask scheduler` and its workers with `dask worker "
                             f"{scheduler}`") from None
        with client:
            yield client
        return
    n = workers or os.cpu_count() or 1
    # ":0": the scheduler's HTTP server on a free port (8787 may be another cluster's).
    # One thread per process: the solver is Python and numba (the GIL); the nanny keeps
    # BLAS/MKL to one thread per worker, so n workers use n cores
    with LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                      dashboard_address=":0") as cluster, Client(cluster) as client:
        yield client


class DaskMap:
    """``map(function, groups)`` for :func:`~contactlcp.study.runner.run_study` on
    ``client``: one task per group, the rows of each group in the order given.
    ``progress(cases)`` is called (here, in the caller's process) as each task comes back,
    with the number of its cases."""

    def __init__(self, client, progress=None):
        self.client = client
        self.progress = progress

    @property
    def threads(self) -> int:
        """Worker threads of the cluster (the tasks that run at once)."""
        return sum(self.client.nthreads().values())

    def chunk(self, n_cases: int) -> int:
        """The ``chunk`` to give ``run_study`` for ``n_cases`` on this cluster."""
        return chunk_size(n_cases, self.threads)

    def __call__(self, function, groups):
        """The rows of each group, group by group as they come back (not in the order
        given: ``run_study`` sorts the rows by case), so that the groups finished before
        an interrupt are kept."""
        from distributed import as_completed

        groups = list(groups)
        futures = self.client.map(function, groups, pure=False, retries=1)
        unit = {f.key: g for f, g in zip(futures, groups)}
        try:
            for future in as_completed(futures):
                group = unit[future.key]
                if future.status == "finished":
                    rows = future.result()
                else:                   # raised twice, or its workers were lost too often
                    try:
                        error = future.exception()
                    except Exception as e:  # noqa: BLE001 — cancelled: the reason is the error
                        error = e
                    rows = failed_rows(group, error)
                future.release()
                if self.progress is not None:
                    self.progress(len(group.cases))
                yield rows
        finally:                        # interrupted: what is still running is dropped
            self.client.cancel([f for f in futures if not f.done()])
