"""The time loop: a Solver, a stop time, and named writers and callbacks on schedules.

    sim = Simulation(solver, stop_time=14.0)
    sim.writers["vtu"] = VTUSeries(outdir, schedule=TimeInterval(0.1))
    sim.callbacks["gauges"] = GaugeSampler(x, series, schedule=TimeInterval(0.01))
    sim.run()

Before the events due at a step the solver's host arrays are made current (a GPU solver
keeps its state on the device), unless each of them says `on_device = True`: it acts through
the solver's own methods (settling's damping). Steps are shortened so that every
TimeInterval lands exactly. Writers are closed (their
files flushed) however the run ends, so nothing already computed is lost.
"""

from __future__ import annotations

import contextlib
import math
import signal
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
        self.wall_time = 0.0  # s of stepping in this process
        self.wall_time_before = 0.0  # s of stepping before the checkpoint it resumed from
        self._running_since: float | None = None
        self.stop_signal: int | None = None  # set (by a signal handler) to stop cleanly
        self._first_step = 0  # the step this process started from (a resumed run's)

    @property
    def t(self) -> float:
        return self.solver.t

    @property
    def steps(self) -> int:
        return self.solver.steps

    def _events(self) -> list[Scheduled]:
        return [*self.callbacks.values(), *self.writers.values()]

    def _fire(self) -> None:
        due = [e for e in self._events() if e.schedule.due(self.t, self.steps)]
        if any(not getattr(e, "on_device", False) for e in due):
            self.solver.sync_host()  # events read (and a few write) the host arrays
        for event in due:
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

    def run(self, resumed: bool = False) -> None:
        """Step to the stop time. With `stop_signal` set (by a signal handler) the run stops
        after the step in progress and its events. A "checkpoint" writer, when there is one,
        writes a last checkpoint however the loop ended (unless an exception ended it).
        `resumed`: the state comes from a checkpoint, taken after its step's events fired,
        so they do not fire again."""
        import time

        start = self._running_since = time.perf_counter()
        self._first_step = self.steps
        try:
            if not resumed:
                self._fire()
            while not self.done() and self.stop_signal is None:
                self.solver.step(self._dt())
                self._fire()
            self.solver.sync_host()
            if "checkpoint" in self.writers:  # however it ended: resume, or extend it
                self.writers["checkpoint"](self)
        finally:
            self.wall_time += time.perf_counter() - start
            self._running_since = None
            for event in self._events():
                close = getattr(event, "close", None)
                if close is not None:
                    close(self)

    def elapsed(self) -> float:
        """Seconds of stepping this run has taken so far, its segments before a resume
        included (what a checkpoint records, and what an uninterrupted run would have taken)."""
        import time

        running = 0.0 if self._running_since is None else time.perf_counter() - self._running_since
        return self.wall_time_before + self.wall_time + running

    @property
    def particle_steps_per_second(self) -> float:
        steps = self.steps - self._first_step
        return steps * self.solver.particles.n / self.wall_time if self.wall_time else math.nan


@contextlib.contextmanager
def stopping_on_signals(sim: Simulation):
    """SIGINT and SIGTERM end the run cleanly after the step in progress (Simulation.run)
    while in this block (main thread only, where Python delivers signals)."""
    def stop(signum, frame):
        sim.stop_signal = signum

    old = {s: signal.signal(s, stop) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)
