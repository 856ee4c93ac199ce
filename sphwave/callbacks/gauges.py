"""In-run gauges: the free-surface elevation at fixed x, and the run-up on a sloping bed."""

from __future__ import annotations

import numpy as np

from sphwave.io.timeseries import TimeSeriesFile
from sphwave.particles import FLUID
from sphwave.probes import Cloud, free_surface, volume_surface


class GaugeSampler:
    """Free-surface elevation eta = z_surface - h at each gauge x, by the kernel sum and by
    the water's volume (probes.py) -> /gauges/{time, eta, eta_volume}."""

    def __init__(self, x: tuple[float, ...], series: TimeSeriesFile, schedule) -> None:
        self.x = tuple(x)
        self.series = series
        self.schedule = schedule
        series.set_static("gauges/x", np.array(self.x), "m")

    def __call__(self, sim) -> None:
        s = sim.solver
        cloud, plate, fl = Cloud.of_solver(s), s.solids.plate, s.flume
        eta = [free_surface(cloud, s.kernel, plate, x, fl.floor(x)) - fl.depth for x in self.x]
        by_volume = [volume_surface(cloud, fl, x, s.piston_x()) - fl.depth for x in self.x]
        self.series.append("gauges", {"time": s.t, "eta": np.array(eta),
                                      "eta_volume": np.array(by_volume)},
                           {"time": "s", "eta": "m", "eta_volume": "m"})


class RunupProbe:
    """The water's edge on a sloping bed (SlopingBed.shoreline) -> /runup/{time, x, z,
    runup}, runup = z - h, the height of the edge above the still-water level."""

    UNITS = {"time": "s", "x": "m", "z": "m", "runup": "m"}

    def __init__(self, series: TimeSeriesFile, schedule) -> None:
        self.series = series
        self.schedule = schedule

    def __call__(self, sim) -> None:
        s = sim.solver
        p, fl = s.particles, s.flume
        x, z = fl.bed.shoreline(p.pos[p.kind == FLUID])
        self.series.append("runup", {"time": s.t, "x": x, "z": z, "runup": z - fl.depth},
                           self.UNITS)
