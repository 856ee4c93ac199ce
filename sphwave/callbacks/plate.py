"""The plate's pressures and vertical force, in the run."""

from __future__ import annotations

import numpy as np

from sphwave.io.timeseries import TimeSeriesFile
from sphwave.probes import Cloud, plate_pressures


class PlateProbes:
    """Pressure just above and below the plate at x_probe, and the vertical force per unit
    width F_z (probes.plate_pressures) -> /plate."""

    UNITS = {"time": "s", "pressure_above": "Pa", "pressure_below": "Pa",
             "force_z": "N/m"}

    def __init__(self, solver, series: TimeSeriesFile, schedule, x_probe: float) -> None:
        self.x_probe = x_probe
        self.series = series
        self.schedule = schedule
        series.set_static("plate/x_probe", np.array(x_probe), "m")
        series.set_static("plate/faces", np.array(solver.flume.plate.faces), "m")

    def __call__(self, sim) -> None:
        s = sim.solver
        force, above, below = plate_pressures(Cloud.of_solver(s), s.kernel, s.flume.plate,
                                              s.press, self.x_probe)
        self.series.append("plate", {"time": s.t, "pressure_above": above,
                                     "pressure_below": below, "force_z": force}, self.UNITS)
