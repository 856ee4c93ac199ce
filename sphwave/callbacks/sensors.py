"""Pressure sensors on the solids' faces, in the run."""

from __future__ import annotations

import numpy as np

from sphwave.io.timeseries import TimeSeriesFile
from sphwave.probes import Cloud, sensor_pressures
from sphwave.sensors import PressureSensor


class SensorSampler:
    """Each sensor's mean pressure (probes.sensor_pressures) -> /probes/{time, pressure};
    the sensors' centres on their faces in /probes/points, their size in /probes/size."""

    UNITS = {"time": "s", "pressure": "Pa"}

    def __init__(self, sensors: list[PressureSensor], series: TimeSeriesFile, schedule) -> None:
        self.sensors = sensors
        self.series = series
        self.schedule = schedule
        series.set_static("probes/points", np.array([s.centre for s in sensors]), "m")
        series.set_static("probes/size", np.array(sensors[0].size), "m")

    def __call__(self, sim) -> None:
        s = sim.solver
        p = sensor_pressures(Cloud.of_solver(s), s.kernel, s.solids.plate, s.press,
                             self.sensors)
        self.series.append("probes", {"time": s.t, "pressure": p}, self.UNITS)
