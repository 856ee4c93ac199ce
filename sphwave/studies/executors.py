"""Where a study's runs go: one after another in this process, or on Dask distributed.

`run_all(specs)` runs them in turn; `workers=N` starts a local Dask cluster of N worker
processes, each run with cores / N Numba threads; `scheduler="tcp://host:8786"` submits to a
running Dask scheduler (a cluster started by hand, or by dask-jobqueue on SLURM or PBS), each
run with the Numba threads its worker has. Each run is one task; a worker that dies takes its
run with it and Dask gives the run to another worker, where it starts again (or goes on
from its checkpoint). The rows come back in the order of `specs`, wherever they ran. Dask is
imported only here, and only when it is asked for (`pip install "sphwave[cluster]"`).
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Sequence

from sphwave.callbacks.progress import hms
from sphwave.scene import SceneError
from sphwave.studies.runs import RunSpec, finished_row, run_one


class StudyProgress:
    """One line for the whole study: runs done, running and left, and the ETA from the
    finished runs' wall times (rewritten in place on a terminal, a new line per change
    otherwise)."""

    def __init__(self, total: int, parallel: int, stream=None, enabled: bool = True) -> None:
        self.total, self.parallel = total, max(parallel, 1)
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.walls: list[float] = []
        self.start = time.perf_counter()

    def finished(self, wall: float) -> None:
        """A run finished here in `wall` seconds (a reused row does not count)."""
        self.walls.append(wall)

    def update(self, done: int, running: int) -> None:
        if not self.enabled:
            return
        left = self.total - done - running
        line = f"study: {done}/{self.total} done, {running} running, {left} left"
        if self.walls and done < self.total:
            mean = sum(self.walls) / len(self.walls)
            line += f", ETA {hms(mean * (self.total - done) / self.parallel)}"
        line += f" ({hms(time.perf_counter() - self.start)} so far)"
        tty = getattr(self.stream, "isatty", lambda: False)()
        end = "\n" if not tty or done == self.total else ""
        self.stream.write(("\r" if tty else "") + line + end)
        self.stream.flush()


def run_all(specs: Sequence[RunSpec], workers: int | None = None, scheduler: str | None = None,
            progress: bool = True, threads: int | None = None) -> list[dict]:
    """Every spec's row, in order; sequential unless `workers` or `scheduler` is given.
    `threads`: Numba threads per run (default: this process's in turn, cores / workers on a
    local cluster, each worker's own on a scheduler)."""
    if workers is not None and workers < 1:
        raise SceneError(f"--workers = {workers}: must be 1 or more")
    if workers is not None and scheduler is not None:
        raise SceneError("--workers and --scheduler: give one (a scheduler has its workers)")
    if workers is None and scheduler is None:
        return _sequential(specs, progress)
    return _on_dask(specs, workers, scheduler, progress, threads)


def _sequential(specs: Sequence[RunSpec], progress: bool) -> list[dict]:
    bar = StudyProgress(len(specs), 1, enabled=progress)
    rows = []
    for spec in specs:
        reused = finished_row(spec) is not None
        bar.update(len(rows), 1)
        rows.append(run_one(spec))
        if not reused:
            bar.finished(rows[-1]["wall_s"])
    bar.update(len(rows), 0)
    return rows


def _on_dask(specs: Sequence[RunSpec], workers: int | None, scheduler: str | None,
             progress: bool, threads: int | None) -> list[dict]:
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise SceneError("--workers and --scheduler need Dask distributed: "
                         'pip install "sphwave[cluster]"') from None
    if scheduler is not None:
        cluster = None
        client = _connect(Client, scheduler)
    else:
        # one thread per Dask worker process, cores / N Numba threads inside each run
        threads = threads or max(1, (os.cpu_count() or 1) // workers)
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        parallel = len(client.scheduler_info()["workers"]) or 1
        bar = StudyProgress(len(specs), parallel, enabled=progress)
        futures = {client.submit(run_one, spec, threads, pure=False, key=_key(i, spec)): i
                   for i, spec in enumerate(specs)}
        rows: list[dict | None] = [None] * len(specs)
        bar.update(0, min(parallel, len(specs)))
        for done, future in enumerate(as_completed(futures), start=1):
            i = futures[future]
            rows[i] = future.result()
            bar.finished(rows[i]["wall_s"])
            bar.update(done, min(parallel, len(specs) - done))
        return rows
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


CONNECT_TIMEOUT = 10.0  # s a scheduler has to answer


def _connect(client_class, address: str):
    """A client of the scheduler at `address`, or a SceneError naming it."""
    try:
        return client_class(address, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError, TypeError) as err:
        raise SceneError(f"--scheduler {address}: no Dask scheduler answered there within "
                         f"{CONNECT_TIMEOUT:g} s ({type(err).__name__}: {err}); give the "
                         "address it prints, e.g. tcp://host:8786") from None


def _key(i: int, spec: RunSpec) -> str:
    return f"sphwave-run-{i}-{spec.outdir.name}-{time.time_ns()}"
