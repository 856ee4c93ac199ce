import os

import numpy as np

from sphwave.particles import FLUID

os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")


class SpeedLog:
    """A callback: appends (t, largest fluid speed) to `out` on `schedule`."""

    def __init__(self, out: list, schedule) -> None:
        self.schedule = schedule
        self.out = out

    def __call__(self, sim) -> None:
        p = sim.solver.particles
        f = p.kind == FLUID
        self.out.append((sim.t, float(np.sqrt((p.vel[f] ** 2).sum(axis=1)).max())))
