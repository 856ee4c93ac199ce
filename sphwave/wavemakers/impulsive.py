"""A piston that starts impulsively (a hard case)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ImpulsivePiston:
    """A piston that starts at full speed with no ramp: u = speed for 0 <= t < duration,
    then at rest (a hard case: an impulsive start sends a pressure wave through the fluid)."""

    speed: float  # m/s
    duration: float  # s

    back = 0.0  # it never moves behind x = 0

    @property
    def stroke(self) -> float:
        return self.speed * self.duration

    def position(self, t: float) -> float:
        return self.speed * min(max(t, 0.0), self.duration)

    def velocity(self, t: float) -> float:
        return self.speed if 0.0 <= t < self.duration else 0.0
