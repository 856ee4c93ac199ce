"""Run diagnostics: mass, energies, time step, speeds, densities and the fluid's penetration
into the solids."""

from __future__ import annotations

import math

import numpy as np

from sphwave.io.timeseries import TimeSeriesFile
from sphwave.particles import FLUID
from sphwave.probes import energies


class Diagnostics:
    """Mass, energies, dt, max speed, density range, the count of escaped particles
    (Flume.escaped) and the deepest penetration of the fluid into a solid (Flume.penetration)
    -> /diagnostics."""

    UNITS = {"time": "s", "dt": "s", "mass": "kg/m", "kinetic_energy": "J/m",
             "potential_energy": "J/m", "elastic_energy": "J/m", "wall_elastic_energy": "J/m",
             "max_speed": "m/s", "rho_min": "kg/m^3",
             "rho_max": "kg/m^3", "escaped": "1", "max_penetration": "m"}

    def __init__(self, series: TimeSeriesFile, schedule) -> None:
        self.series = series
        self.schedule = schedule

    def __call__(self, sim) -> None:
        s = sim.solver
        p = s.particles
        f = p.kind == FLUID
        m, v, rho = p.mass[f], p.vel[f], p.rho[f]
        speed2 = (v * v).sum(axis=1)
        depth, escaped = s.flume.penetration_and_escaped(p.pos[f], s.piston_x())
        kinetic, potential = energies(p.pos, p.vel, p.mass, p.kind, s.gravity)
        row = {
            "time": s.t, "dt": s.dt, "mass": math.fsum(m),  # exact, whatever the order
            "kinetic_energy": kinetic, "potential_energy": potential,
            # the compression energy, sum m e(rho) (eos.py), of the fluid and of the walls
            "elastic_energy": (m * s.eos.elastic_energy(rho)).sum(),
            "wall_elastic_energy": (p.mass[~f] * s.eos.elastic_energy(p.rho[~f])).sum(),
            "max_speed": math.sqrt(speed2.max()), "rho_min": rho.min(), "rho_max": rho.max(),
            "escaped": float(escaped.sum()),
            # the deepest fluid centre behind any solid surface: a slow leak shows here long
            # before the watchdog's test (Flume.escaped, a quarter spacing deep) trips
            "max_penetration": float(np.nanmax(depth)) if depth.size else 0.0,
        }
        self.series.append("diagnostics", row, self.UNITS)
