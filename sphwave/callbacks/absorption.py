"""Active absorption at the paddle (wavemakers/absorbing.py): each step, the surface a kernel
support in front of the piston's face, against the wave the paddle means to make there."""

from __future__ import annotations

import numpy as np

from sphwave.io.timeseries import TimeSeriesFile
from sphwave.probes import Cloud, free_surface


class ActiveAbsorption:
    """Measures eta at x = X(t) + 2h, subtracts the target wave there and hands the rest,
    the wave coming back, to the AbsorbingPiston, every step; records /absorption/{time,
    eta, target, dx, du} every `record_every` calls."""

    UNITS = {"time": "s", "eta": "m", "target": "m", "dx": "m", "du": "m/s"}

    def __init__(self, motion, series: TimeSeriesFile, schedule, record_every: int = 10
                 ) -> None:
        self._motion = motion  # an AbsorbingPiston
        self.series = series
        self.schedule = schedule
        self.record_every = record_every
        self._calls = 0

    def __call__(self, sim) -> None:
        s = sim.solver
        motion, fl = self._motion, s.flume
        x = s.piston_x() + 2.0 * s.kernel.h
        eta = free_surface(Cloud.of_solver(s), s.kernel, s.solids.plate, x, fl.floor(x)) \
            - fl.depth
        target = motion.target.surface(x, s.t, motion.depth, motion.gravity)
        motion.correct(s.t, eta - target)
        if self._calls % self.record_every == 0:
            self.series.append("absorption", {"time": s.t, "eta": eta, "target": target,
                                              "dx": motion.dx, "du": motion.du}, self.UNITS)
        self._calls += 1

    def checkpoint_state(self) -> dict:
        return {"paddle": np.array(self._motion.state()), "calls": self._calls}

    def restore_checkpoint(self, state: dict) -> None:
        self._motion.restore(state["paddle"])
        self._calls = int(state["calls"])
