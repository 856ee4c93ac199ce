"""The time loop: a Solver, a stop time, and named writers and callbacks on schedules.

    sim = Simulation(solver, stop_time=14.0)
    sim.writers["vtu"] = VTUSeries(outdir, schedule=TimeInterval(0.1))
    sim.callbacks["gauges"] = GaugeSampler(x, series, schedule=TimeInterval(0.01))
    sim.run()

Steps are shortened so that every TimeInterval lands exactly. Writers are closed (their
files flushed) however the run ends, so nothing already computed is lost.
"""

from __future__ import annotations

import math
from typing import Protocol

from sphwave.solver import Solver


class Scheduled(Protocol):
    schedule: object

    def __call__(self, sim: Simulation) -> None: ...


class Simulation:
    def __init__(self, solver: Solver, stop_time: float, max_steps: int | None = None) -> None:
        self.solver = solver
        self.stop_time = stop_time
        self.max_steps = max_steps
        self.writers: dict[str, Scheduled] = {}
        self.callbacks: dict[str, Scheduled] = {}
        self.wall_time = 0.0

    @property
    def t(self) -> float:
        return self.solver.t

    @property
    def steps(self) -> int:
        return self.solver.steps

    def _events(self) -> list[Scheduled]:
        return [*self.callbacks.values(), *self.writers.values()]

    def _fire(self) -> None:
        for event in self._events():
            if event.schedule.due(self.t, self.steps):
                event(self)

    def _dt(self) -> float:
        """The stable dt, shortened to land on the next scheduled time (never a sliver)."""
        dt = self.solver.stable_dt()
        target = min([self.stop_time, *(e.schedule.next_time() for e in self._events())])
        remaining = target - self.t
        if remaining <= dt:
            return max(remaining, 1e-12)
        if remaining < 2.0 * dt:
            return 0.5 * remaining
        return dt

    def done(self) -> bool:
        if self.max_steps is not None and self.steps >= self.max_steps:
            return True
        return self.t >= self.stop_time - 1e-9 * max(1.0, self.stop_time)

    def run(self) -> None:
        import time

        start = time.perf_counter()
        try:
            self._fire()
            while not self.done():
                self.solver.step(self._dt())
                self._fire()
        finally:
            self.wall_time += time.perf_counter() - start
            for event in self._events():
                close = getattr(event, "close", None)
                if close is not None:
                    close(self)

    @property
    def particle_steps_per_second(self) -> float:
        return self.steps * self.solver.particles.n / self.wall_time if self.wall_time else math.nan
