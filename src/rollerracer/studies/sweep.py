"""Run a study: the missing chunks as Dask tasks (or serially), committed as they finish.

``run_study(study, out)`` creates the Zarr store (or checks that an existing one holds the
same study), submits one task per chunk not yet done to a ``dask.distributed`` cluster -- a
``LocalCluster`` with one single-threaded worker process per core by default, or the
scheduler at ``scheduler`` -- and writes each result as it arrives (the client is the only
writer, so workers need no access to the store). Running it again after a crash computes
only the chunks still missing, and those whose files can no longer be read; the finished
store gets consolidated metadata.
"""

from __future__ import annotations

import os
import time
from collections import Counter
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..progress import Progress
from .catalogue import ERROR_CODES
from .compute import compute_chunk
from .spec import Study
from .store import consolidate, create_or_check, damaged_chunks, done_chunks, write_chunk

__all__ = ["SweepReport", "run_study", "local_cluster", "WORKER_MMAP_THRESHOLD"]


@dataclass(frozen=True)
class SweepReport:
    """What a sweep did: chunks in all, already done before, computed now; error counts."""

    path: Path
    points: int
    chunks: int
    already_done: int
    computed: int
    seconds: float
    errors: dict[str, int] = field(default_factory=dict)


def run_study(study: Study, out: str | Path, *, scheduler: str | None = None,
              workers: int | None = None, processes: bool = True, serial: bool = False,
              progress: bool = True, client=None) -> SweepReport:  # fmt: skip
    """Compute every chunk of ``study`` not yet committed in the store ``out``.

    Parameters
    ----------
    scheduler
        Address of a running dask scheduler (``tcp://host:8786``); default: a new LocalCluster.
    workers
        Workers of the LocalCluster (default: the number of cores).
    processes
        LocalCluster workers as processes (default) or as threads of this process.
    serial
        No Dask at all: the chunks one after the other in this process.
    client
        An existing ``distributed.Client`` to use (not closed here).
    """
    out = Path(out)
    start = time.perf_counter()
    create_or_check(study, out)
    done = done_chunks(out)
    if done.any():  # a resumed store: damaged chunk files are computed again
        for i in damaged_chunks(study, out):
            done[i] = 0
    missing = [int(i) for i in np.flatnonzero(done == 0)]
    bar = _progress(study.n_chunks, int(done.sum()), progress)
    try:
        if serial or not missing:
            for i in missing:
                write_chunk(study, out, i, compute_chunk(study, i))
                bar.update(1)
        elif client is not None:
            _run_on(client, study, out, missing, bar)
        else:
            from distributed import Client

            if scheduler is not None:
                with Client(scheduler) as c:
                    _run_on(c, study, out, missing, bar)
            else:
                with local_cluster(workers, processes) as cluster, Client(cluster) as c:
                    _run_on(c, study, out, missing, bar)
    finally:
        bar.close()
    consolidate(out)
    return SweepReport(out, study.size, study.n_chunks, study.n_chunks - len(missing),
                       len(missing), time.perf_counter() - start, _errors(out))  # fmt: skip


#: glibc's threshold above which an allocation gets its own mmap, for the LocalCluster's
#: workers: Dask's nannies set MALLOC_TRIM_THRESHOLD_, which freezes this threshold at 128 KiB,
#: so every large NumPy temporary of the grid engine was mapped and unmapped anew and a chunk
#: cost its worker about twice the CPU of the same chunk in this process (measured:
#: benchmarks/RESULTS.md, "Sweeps on Dask"); 32 MiB is glibc's largest value.
WORKER_MMAP_THRESHOLD = 32 * 1024 * 1024


@contextmanager
def local_cluster(workers: int | None = None, processes: bool = True):
    """A ``LocalCluster`` of ``workers`` single-threaded workers (default: one per core),
    with :data:`WORKER_MMAP_THRESHOLD` in the workers' environment; closed on exit."""
    import dask
    from distributed import LocalCluster

    n = workers or os.cpu_count() or 1
    environ = {"distributed.nanny.pre-spawn-environ.MALLOC_MMAP_THRESHOLD_":
               WORKER_MMAP_THRESHOLD}
    with dask.config.set(environ), LocalCluster(
            n_workers=n, threads_per_worker=1, processes=processes,
            dashboard_address=None) as cluster:  # fmt: skip
        yield cluster


def _run_on(client, study: Study, out: Path, missing: list[int], bar) -> None:
    from distributed import as_completed

    payload = client.scatter(study.payload(), broadcast=True)
    futures = {client.submit(compute_chunk, payload, i, pure=False): i for i in missing}
    for future in as_completed(futures):
        write_chunk(study, out, futures[future], future.result())
        bar.update(1)
        future.release()


def _errors(out: Path) -> dict[str, int]:
    import zarr

    root = zarr.open_group(str(out), mode="r", zarr_format=3)
    codes = Counter(np.asarray(root["error"][...]).ravel().tolist())
    names = {v: k for k, v in ERROR_CODES.items()}
    return {names.get(c, str(c)): n for c, n in sorted(codes.items()) if c != 0}


def _progress(total: int, initial: int, enabled: bool) -> Progress:
    """A bar on a terminal, one line per committed chunk elsewhere (:mod:`rollerracer.progress`)."""
    return Progress("sweep", total, enabled=enabled, unit="chunk", initial=initial)
