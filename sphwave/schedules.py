"""When writers and callbacks fire (after Oceananigans' schedules)."""

from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass, field


@dataclass
class TimeInterval:
    """Every `interval` seconds of simulated time, t = 0 included. The time loop shortens
    steps so that the simulation lands exactly on these times."""

    interval: float
    _next: float = field(default=0.0, init=False)

    def next_time(self) -> float:
        return self._next

    def due(self, t: float, steps: int) -> bool:
        if t >= self._next - 1e-9 * self.interval:
            self._next = (math.floor(t / self.interval + 1e-6) + 1) * self.interval
            return True
        return False


@dataclass
class IterationInterval:
    """Every n steps (step 0 included)."""

    n: int

    def next_time(self) -> float:
        return math.inf

    def due(self, t: float, steps: int) -> bool:
        return steps % self.n == 0


@dataclass
class Never:
    """Never fires (an event that only runs when asked)."""

    def next_time(self) -> float:
        return math.inf

    def due(self, t: float, steps: int) -> bool:
        return False


@dataclass
class WallTimeInterval:
    """Every `seconds` of wall-clock time (the first call fires)."""

    seconds: float
    _last: float = field(default=-math.inf, init=False)

    def next_time(self) -> float:
        return math.inf

    def due(self, t: float, steps: int) -> bool:
        now = _time.monotonic()
        if now - self._last >= self.seconds:
            self._last = now
            return True
        return False
