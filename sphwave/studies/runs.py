"""One run of a study or a sweep, wherever it runs: in this process or on a Dask worker.

A `RunSpec` is a scene, the folder it writes into and the values that name it in the table.
`run_one` runs it and returns its table row: the values, the status ("ok", or "stopped" with
the watchdog's message), particles, steps, wall time and the metrics the spec names, computed
where the run's files are. It writes the row to `result.json` in the run's folder with the
hash of the resolved scene (`scene_hash`), so that the same study run again reuses the row
instead of running it again, and it goes on from the run's checkpoint when there is one for
the same scene (checkpoint.py). The run's own messages go to `run.log` in its folder.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import socket
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

import h5py
import numba
import tomli_w

from sphwave.scene import Scene, SceneError, scene_to_dict

RESULT = "result.json"
LOG = "run.log"


class RunSpec(NamedTuple):
    """A run of a study: `values` name it in the table (e.g. {"position": "B"}), `metrics`
    (outdir, scene) -> dict its table's columns beyond the standard ones."""

    scene: Scene
    outdir: Path
    values: dict
    metrics: Callable[[Path, Scene], dict] | None = None


class StudyInterrupted(RuntimeError):
    """SIGINT or SIGTERM stopped a run of a sequential study (its checkpoint is written)."""

    def __init__(self, signum: int) -> None:
        super().__init__(f"stopped by signal {signum}")
        self.signum = signum


def scene_text(scene: Scene) -> str:
    """The resolved scene as TOML, without the provenance header (what the checkpoint keeps)."""
    return tomli_w.dumps(scene_to_dict(scene))


def scene_hash(scene: Scene) -> str:
    """SHA-256 of the resolved scene (the same scene gives the same hash on any machine)."""
    return hashlib.sha256(scene_text(scene).encode()).hexdigest()


def finished_row(spec: RunSpec) -> dict | None:
    """The row a completed run of this very scene left in its folder, or None."""
    path = spec.outdir / RESULT
    try:
        done = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return done["row"] if done.get("scene_hash") == scene_hash(spec.scene) else None


def run_one(spec: RunSpec, threads: int | None = None) -> dict:
    """Run `spec` (or reuse its finished row) and return its table row. `threads`: Numba
    threads for this run (None: as the process has them)."""
    row = finished_row(spec)
    if row is not None:
        return row
    if threads is not None:
        most = numba.config.NUMBA_NUM_THREADS
        if not 1 <= threads <= most:  # on a remote worker, its own count
            raise SceneError(f"--threads = {threads}: must be between 1 and {most} on the "
                             f"machine that runs {spec.outdir.name} ({socket.gethostname()})")
        numba.set_num_threads(threads)
    spec.outdir.mkdir(parents=True, exist_ok=True)
    with open(spec.outdir / LOG, "a", buffering=1) as log, \
            contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        row = _run_logged(spec, log)
    _write_atomic(spec.outdir / RESULT, json.dumps(
        {"scene_hash": scene_hash(spec.scene), "row": row}, indent=2))
    return row


def _run_logged(spec: RunSpec, log) -> dict:
    from sphwave.callbacks import InstabilityError
    from sphwave.checkpoint import NAME as CHECKPOINT
    from sphwave.run import make_simulation
    from sphwave.simulation import stopping_on_signals

    resume = _checkpoint_is_for(spec)
    log.write(f"{_now()} start: pid {os.getpid()} on {socket.gethostname()}, "
              f"{numba.get_num_threads()} Numba threads"
              f"{', resuming from ' + CHECKPOINT if resume else ''}\n")
    sim = make_simulation(spec.scene, spec.outdir, progress=False, resume=resume)
    status, message = "ok", ""
    signals = (stopping_on_signals(sim) if threading.current_thread() is threading.main_thread()
               else contextlib.nullcontext())
    try:
        with signals:
            sim.run(resumed=resume)
    except InstabilityError as err:  # a row with the watchdog's message, not a failed study
        status, message = "stopped", str(err).splitlines()[0]
    if sim.stop_signal is not None:
        log.write(f"{_now()} stopped by signal {sim.stop_signal} at t = {sim.t:.6g} s; "
                  "the checkpoint is written\n")
        raise StudyInterrupted(sim.stop_signal)
    row = {**spec.values, "status": status, "message": message,
           "particles": sim.solver.particles.n, "steps": sim.steps, "t_end": sim.t,
           "wall_s": sim.elapsed()}
    if spec.metrics is not None:
        try:
            row.update(spec.metrics(spec.outdir, spec.scene))
        except (KeyError, ValueError, IndexError, SceneError) as err:  # e.g. no crest yet
            row["message"] = (message + "; " if message else "") + f"metrics: {err}"
    log.write(f"{_now()} {status}: t = {sim.t:.6g} s, {sim.steps} steps, "
              f"{row['wall_s']:.1f} s{': ' + message if message else ''}\n")
    return row


def _checkpoint_is_for(spec: RunSpec) -> bool:
    """Whether the run's folder has a checkpoint written for this very scene."""
    from sphwave.checkpoint import NAME as CHECKPOINT

    path = spec.outdir / CHECKPOINT
    if not path.exists():
        return False
    try:
        with h5py.File(path, "r") as f:
            return str(f.attrs["scene"]) == scene_text(spec.scene)
    except (OSError, KeyError):
        return False


def _now() -> str:
    return time.strftime("%Y-%m-%dT%H:%M:%S")


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
