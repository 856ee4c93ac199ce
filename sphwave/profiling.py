"""Where a run's time goes: exclusive wall time per phase of the step (sort, rates, density
filter, wall reset, integration, boundary motion) and per callback and writer.

`profile_phases(sim)` wraps the solver's pieces and the simulation's events on the instance
(nothing changes for a run that is not profiled); a phase called inside another (the sort
that `rates` starts when the skin is used up) is counted in its own row only.
"""

from __future__ import annotations

import time
from collections import defaultdict

from sphwave.simulation import Simulation

SOLVER_PHASES = {"sort": "sort + pair list", "rates": "rates (pair loop)",
                 "filter_density": "density filter", "reset_walls": "wall reset",
                 "predict": "integrate", "correct": "integrate", "close_density": "integrate",
                 "move_boundaries": "boundary motion", "stable_dt": "time step"}


class PhaseTimes:
    """Exclusive wall time per phase name."""

    def __init__(self) -> None:
        self.total: dict[str, float] = defaultdict(float)
        self._inner = [0.0]  # time spent in phases nested in the running one

    def wrap(self, name: str, fn):
        def timed(*args, **kwargs):
            self._inner.append(0.0)
            t0 = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                spent = time.perf_counter() - t0
                self.total[name] += spent - self._inner.pop()
                self._inner[-1] += spent
        return timed


class _Timed:
    """A callback or writer whose calls are timed (its schedule and close pass through)."""

    def __init__(self, event, timed) -> None:
        self._event = event
        self.schedule = event.schedule
        self._call = timed

    def __call__(self, sim) -> None:
        self._call(sim)

    def __getattr__(self, name: str):  # the event's own attributes (a series, its state)
        return getattr(self._event, name)

    def close(self, sim) -> None:
        close = getattr(self._event, "close", None)
        if close is not None:
            close(sim)


def profile_phases(sim: Simulation) -> PhaseTimes:
    times = PhaseTimes()
    solver = sim.solver
    for method, name in SOLVER_PHASES.items():
        setattr(solver, method, times.wrap(name, getattr(solver, method)))
    for group, kind in ((sim.callbacks, "callback"), (sim.writers, "writer")):
        for key, event in group.items():
            group[key] = _Timed(event, times.wrap(f"{kind}: {key}", event))
    return times


def phase_table(times: PhaseTimes, wall: float) -> str:
    """A Markdown table of the phases, largest first, with the rest as 'other'."""
    rows = sorted(times.total.items(), key=lambda kv: -kv[1])
    other = wall - sum(times.total.values())
    lines = ["| phase | wall (s) | share |", "|---|---:|---:|"]
    for name, t in [*rows, ("other (Python between phases)", other)]:
        lines.append(f"| {name} | {t:.3f} | {100.0 * t / wall:.1f} % |")
    return "\n".join(lines)
