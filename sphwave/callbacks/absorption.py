"""Active absorption at the paddle (wavemakers/absorbing.py): each step, the surface two
kernel supports in front of the piston's face, against the wave the paddle means to make
there."""

from __future__ import annotations

from collections import deque

import numpy as np

from sphwave.io.timeseries import TimeSeriesFile
from sphwave.probes import Cloud, free_surface

# the reading point's distance from the piston, in h: two kernel supports, out of the
# paddle's own support (measured at 2h and 4h: docs/notebook.md, 2026-12-20)
READ_AT = 4.0


class ActiveAbsorption:
    """Measures eta at x_r = X(t) + 4h and subtracts the target wave there: the rest is the
    wave coming back. That wave passes x_r a time lag = 4h / c before it reaches the
    face (c = omega / k at the paddle's tuned period), so each reading goes to the
    AbsorbingPiston that much later, from a delay line (linear in time between steps).
    Handed on at once, the correction would lead the wave by k 4h (0.4 rad at kh = 1 and
    4h = 0.12 m), and a paddle that absorbs with a phase error phi sends back 2 sin(phi / 2)
    of the wave. Records /absorption/{time, eta, target, reflected (the delayed
    reading the paddle gets), dx, du} every `record_every` calls."""

    UNITS = {"time": "s", "eta": "m", "target": "m", "reflected": "m", "dx": "m", "du": "m/s"}

    def __init__(self, motion, series: TimeSeriesFile, schedule, record_every: int = 10
                 ) -> None:
        self._motion = motion  # an AbsorbingPiston
        self.series = series
        self.schedule = schedule
        self.record_every = record_every
        self._calls = 0
        self._t: deque[float] = deque()  # the delay line: the readings' times and values
        self._v: deque[float] = deque()

    def __call__(self, sim) -> None:
        s = sim.solver
        motion, fl = self._motion, s.flume
        x = s.piston_x() + READ_AT * s.kernel.h
        eta = free_surface(Cloud.of_solver(s), s.kernel, s.solids.plate, x, fl.floor(x)) \
            - fl.depth
        target = motion.target.surface(x, s.t, motion.depth, motion.gravity)
        reflected = self._delayed(s.t, eta - target, READ_AT * s.kernel.h / motion.celerity)
        motion.correct(s.t, reflected)
        if self._calls % self.record_every == 0:
            self.series.append("absorption", {"time": s.t, "eta": eta, "target": target,
                                              "reflected": reflected, "dx": motion.dx,
                                              "du": motion.du}, self.UNITS)
        self._calls += 1

    def _delayed(self, t: float, value: float, lag: float) -> float:
        """The reading of t - lag, interpolated between the two readings around it (0 before
        the first: nothing read then has reached the face yet); readings older than the
        one just before t - lag are dropped."""
        self._t.append(t)
        self._v.append(value)
        at = t - lag
        while len(self._t) > 1 and self._t[1] <= at:
            self._t.popleft()
            self._v.popleft()
        if at < self._t[0]:
            return 0.0
        if len(self._t) == 1:
            return self._v[0]
        t0, t1, v0, v1 = self._t[0], self._t[1], self._v[0], self._v[1]
        return v0 + (v1 - v0) * (at - t0) / (t1 - t0)

    def checkpoint_state(self) -> dict:
        return {"paddle": np.array(self._motion.state()), "calls": self._calls,
                "delay_t": np.array(self._t, dtype=np.float64),
                "delay_v": np.array(self._v, dtype=np.float64)}

    def restore_checkpoint(self, state: dict) -> None:
        self._motion.restore(state["paddle"])
        self._calls = int(state["calls"])
        self._t = deque(float(v) for v in state.get("delay_t", ()))
        self._v = deque(float(v) for v in state.get("delay_v", ()))
