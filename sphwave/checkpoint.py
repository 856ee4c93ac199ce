"""Checkpoints: everything a run needs to go on exactly, in one HDF5 file written atomically.

`OUTDIR/checkpoint.h5` holds the solver's state as it stands between two steps (every
particle array in its present order, the rates of the last evaluation, the cell and pair
lists and the positions at the last sort, so that the next steps sum in the same order), the
time, step and dt, the seconds of stepping so far (so that a resumed run's wall time counts
its earlier segments), every event's schedule and accumulated state (`checkpoint_state()` and
`restore_checkpoint()` on the events that have one), the time series so far, and the
resolved scene. A run resumed from it (`sphwave run --resume OUTDIR`) is bit for bit the
uninterrupted run.

A run stopped while settling (time.settle) starts again from the beginning.
"""

from __future__ import annotations

import time
from pathlib import Path

import h5py
import numpy as np

from sphwave.io.atomic import atomic_path
from sphwave.neighbors import PairList
from sphwave.particles import Particles
from sphwave.scene import SceneError
from sphwave.schedules import TimeInterval

NAME = "checkpoint.h5"
FORMAT = 3  # 2: the solver's walls near the surface (_near_surface); 3: the pair list's split
SOLVER_ARRAYS = ("press", "cell", "cell_start", "_pos_sorted", "_pos_n", "_vel_n", "_rho_n",
                 "_near_surface")
RATES = ("acc", "drho", "xsph", "visc_rate")


class Checkpointer:
    """Writes OUTDIR/checkpoint.h5 on its schedule (wall time) and when asked (a signal);
    the last event of a step, so that the state it saves includes every other event's."""

    def __init__(self, directory: str | Path, schedule, scene_text: str) -> None:
        self.path = Path(directory) / NAME
        self.schedule = schedule
        self.scene_text = scene_text
        self.written = 0

    def __call__(self, sim) -> None:
        save(sim, self.path, self.scene_text)
        self.written += 1


def save(sim, path: Path, scene_text: str) -> None:
    s = sim.solver
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as f:
        f.attrs.update({"format": FORMAT, "t": s.t, "steps": s.steps, "dt": s.dt,
                        "sorts": s.sorts, "scene": scene_text, "saved": time.time(),
                        "wall_time_s": sim.elapsed(),
                        "held_at": np.nan if s.piston.held_at is None else s.piston.held_at})
        for name, value in vars(s.particles).items():
            f[f"particles/{name}"] = value
        for name in SOLVER_ARRAYS:
            f[f"solver/{name}"] = getattr(s, name)
        for name in RATES:
            f[f"rates/{name}"] = getattr(s.out, name)
        for name, value in s.pairs._asdict().items():
            f[f"pairs/{name}"] = value
        for name, value in _series_of(sim).rows().items():
            f[f"series/{name}"] = value
        for name, event in _events(sim).items():
            g = f.create_group(f"events/{name}")
            if isinstance(event.schedule, TimeInterval):
                g.attrs["next_time"] = event.schedule.next_time()
            for key, value in getattr(event, "checkpoint_state", dict)().items():
                g[key] = np.asarray(value)


def restore(sim, path: Path) -> None:
    """Put the state saved in `path` into `sim` (built from the same scene, not yet run)."""
    s = sim.solver
    with h5py.File(path, "r") as f:
        if f.attrs.get("format") != FORMAT:
            raise SceneError(f"{path}: not a checkpoint of this sphwave (format "
                             f"{f.attrs.get('format')}, expected {FORMAT})")
        s.particles = Particles(**{k: f[f"particles/{k}"][()] for k in f["particles"]})
        for name in SOLVER_ARRAYS:
            setattr(s, name, f[f"solver/{name}"][()])
        s.out = type(s.out)(*(f[f"rates/{name}"][()] for name in RATES))
        s.pairs = PairList(*(f[f"pairs/{name}"][()] for name in PairList._fields))
        s.t, s.steps, s.dt = float(f.attrs["t"]), int(f.attrs["steps"]), float(f.attrs["dt"])
        s.sorts = int(f.attrs["sorts"])
        s.host_changed()
        sim.wall_time_before = float(f.attrs.get("wall_time_s", 0.0))  # older files: none
        held = float(f.attrs["held_at"])
        s.piston.held_at = None if np.isnan(held) else held
        rows = {}
        if "series" in f:
            f["series"].visititems(lambda name, obj: rows.__setitem__(name, obj[()])
                                   if isinstance(obj, h5py.Dataset) else None)
        _series_of(sim).restore(rows)
        events = _events(sim)
        for name, g in f["events"].items():
            event = events.get(name)
            if event is None:
                continue
            if "next_time" in g.attrs and isinstance(event.schedule, TimeInterval):
                event.schedule._next = float(g.attrs["next_time"])
            if hasattr(event, "restore_checkpoint"):
                event.restore_checkpoint({key: g[key][()] for key in g})


def checkpoint_scene(outdir: str | Path):
    """The scene a checkpoint in `outdir` was written for."""
    import tomllib

    from sphwave.scene import scene_from_dict

    path = Path(outdir) / NAME
    if not path.exists():
        raise SceneError(f"--resume {outdir}: no {NAME} there (a run writes one every "
                         "output.checkpoint seconds of wall time and when a signal stops it)")
    try:
        with h5py.File(path, "r") as f:
            text = str(f.attrs["scene"])
    except (OSError, KeyError) as err:
        raise SceneError(f"--resume {outdir}: {NAME} is not readable ({err})") from err
    return scene_from_dict(tomllib.loads(text))


def _events(sim) -> dict:
    return {**{f"callback:{k}": v for k, v in sim.callbacks.items()},
            **{f"writer:{k}": v for k, v in sim.writers.items()}}


def _series_of(sim):
    writer = sim.writers.get("timeseries")
    if writer is None:
        raise ValueError("a checkpoint needs the run's time-series writer")
    return writer.series
