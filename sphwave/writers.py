"""Scheduled writers: the VTU series (+ .pvd) and the HDF5 time-series file."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sphwave.io.timeseries import TimeSeriesFile
from sphwave.io.vtu import write_pvd, write_vtu
from sphwave.schedules import TimeInterval


def snapshot_field_data(sim) -> dict[str, float]:
    s = sim.solver
    return {"time": s.t, "step": float(s.steps), "smoothing_length": s.kernel.h,
            "kernel": float(s.kernel.kind), "dp": s.flume.dp, "depth": s.flume.depth}


class VTUSeries:
    """particles_NNNNNN.vtu at each scheduled time and particles.pvd listing them all."""

    def __init__(self, directory: str | Path, schedule: TimeInterval,
                 prefix: str = "particles") -> None:
        self.directory = Path(directory)
        self.schedule = schedule
        self.prefix = prefix
        self.entries: list[tuple[float, str]] = []

    def __call__(self, sim) -> None:
        s = sim.solver
        p = s.particles
        name = f"{self.prefix}_{len(self.entries):06d}.vtu"
        write_vtu(self.directory / name, p.pos, p.vel, s.press, p.rho, p.mass, p.kind, p.pid,
                  snapshot_field_data(sim))
        self.entries.append((s.t, name))
        write_pvd(self.directory / f"{self.prefix}.pvd", self.entries)

    def checkpoint_state(self) -> dict:
        return {"times": np.array([t for t, _ in self.entries], dtype=np.float64)}

    def restore_checkpoint(self, state: dict) -> None:
        self.entries = [(float(t), f"{self.prefix}_{i:06d}.vtu")
                        for i, t in enumerate(state["times"])]


class TimeSeriesWriter:
    """Flushes the in-memory HDF5 time series to disk on schedule and at the end."""

    def __init__(self, series: TimeSeriesFile, schedule: TimeInterval) -> None:
        self.series = series
        self.schedule = schedule

    def __call__(self, sim) -> None:
        self.series.flush()

    def close(self, sim) -> None:
        self.series.attrs["steps"] = sim.steps
        self.series.attrs["wall_time_s"] = sim.elapsed()
        self.series.attrs["particles"] = sim.solver.particles.n
        self.series.flush()
