"""The progress line of a run."""

from __future__ import annotations

import math
import sys
import time


class Progress:
    """One status line: simulated time, steps, particle-steps/s and the ETA."""

    def __init__(self, schedule, stream=None, label: str = "") -> None:
        self.schedule = schedule
        self.stream = stream or sys.stderr
        self.label = f"{label} " if label else ""
        self.start = time.perf_counter()
        self.start_steps = 0

    def __call__(self, sim) -> None:
        s = sim.solver
        wall = time.perf_counter() - self.start
        if s.steps == 0:
            self.start = time.perf_counter()
            return
        rate = (s.steps - self.start_steps) * s.particles.n / max(wall, 1e-9)
        frac = s.t / sim.stop_time
        eta = wall * (1.0 - frac) / frac if frac > 0 else math.inf
        bar = "#" * int(30 * frac)
        line = (f"{self.label}[{bar:<30}] t = {s.t:8.4f}/{sim.stop_time:g} s  step {s.steps:7d}  "
                f"dt {s.dt:.2e} s  {rate / 1e6:5.2f} M particle-steps/s  ETA {hms(eta)}")
        tty = getattr(self.stream, "isatty", lambda: False)()
        self.stream.write(("\r" + line) if tty else (line + "\n"))
        self.stream.flush()

    def resumed(self, steps: int) -> None:
        """A resumed run: the rate counts the steps from here."""
        self.start = time.perf_counter()
        self.start_steps = steps

    def close(self, sim) -> None:
        self(sim)
        if getattr(self.stream, "isatty", lambda: False)():
            self.stream.write("\n")


def hms(seconds: float) -> str:
    """h:mm:ss, or --:-- when not finite."""
    if not math.isfinite(seconds):
        return "--:--"
    m, s = divmod(int(seconds), 60)
    h, m = divmod(m, 60)
    return f"{h:d}:{m:02d}:{s:02d}"
