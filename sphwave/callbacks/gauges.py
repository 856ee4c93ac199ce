"""In-run gauges: the free-surface elevation at fixed x, and the run-up on the solids' faces."""

from __future__ import annotations

import numpy as np

from sphwave.io.timeseries import TimeSeriesFile
from sphwave.particles import FLUID
from sphwave.probes import Cloud, free_surface, volume_surface
from sphwave.runup import face_readings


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
    """The water level on each solid face that water can run up (runup.py, Flume.runup_faces)
    -> /runup/{time, z, x, runup} (n_t, n_faces), runup = z - h, the height above the
    still-water level (NaN on a face no water touches), the contact reading likewise as
    /runup/{contact_z, contact_x, contact}, and /runup/faces, their names."""

    UNITS = {"time": "s", "x": "m", "z": "m", "runup": "m", "contact_z": "m", "contact_x": "m",
             "contact": "m"}

    def __init__(self, flume, series: TimeSeriesFile, schedule) -> None:
        self.series = series
        self.schedule = schedule
        names = [f.name for f in flume.runup_faces()]
        series.set_static("runup/faces", np.array(names, dtype="S"))

    def __call__(self, sim) -> None:
        s = sim.solver
        p, fl, g = s.particles, s.flume, s.grid
        readings = []
        for face in fl.runup_faces(s.piston_x()):
            # the particles are sorted by cell, column by column: the columns the face spans
            # (and one either side, for those that moved since the sort) are one slice
            lo = int((face.points[:, 0].min() - g.x0) // g.size) - 1
            hi = int((face.points[:, 0].max() - g.x0) // g.size) + 1
            first = s.cell_start[min(max(lo, 0), g.nx) * g.nz]
            last = s.cell_start[min(max(hi + 1, 0), g.nx) * g.nz]
            near = slice(first, last)
            readings.append(face_readings(p.pos[near][p.kind[near] == FLUID], [face], fl.dp))
        z, x, cz, cx = (np.array([r[j][0] for r in readings]) for j in range(4))
        self.series.append("runup", {"time": s.t, "z": z, "x": x, "runup": z - fl.depth,
                                     "contact_z": cz, "contact_x": cx,
                                     "contact": cz - fl.depth}, self.UNITS)
