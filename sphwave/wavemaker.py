"""Piston wavemakers.

`GoringPiston` (Goring 1978, first order): a piston whose displacement follows the fluid
velocity under a solitary wave, u = c eta / (h + eta), so that

    X(t) = (H / (k h)) [tanh(k (c t - X - lambda)) + tanh(k lambda)]

with k = sqrt(3 H / (4 h^3)), c = sqrt(g (h + H)) and k lambda = 3.8 (the paddle starts at
rest, to 0.1 %). X is found by Newton's method at each call; the stroke is S = 2 H / (k h).
The seed's Eq. (16) prints this relation garbled (tanh of X(t) itself, k/h in place of k);
this is the form that follows from u = dX/dt = c eta / (h + eta).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class GoringPiston:
    height: float  # wave height H (m)
    depth: float  # still-water depth h (m)
    gravity: float = 9.81
    klambda: float = 3.8

    @property
    def k(self) -> float:
        return math.sqrt(3.0 * self.height / (4.0 * self.depth**3))

    @property
    def celerity(self) -> float:
        return math.sqrt(self.gravity * (self.depth + self.height))

    @property
    def lam(self) -> float:
        return self.klambda / self.k

    @property
    def stroke(self) -> float:
        return 2.0 * self.height / (self.k * self.depth)

    @property
    def duration(self) -> float:
        """Time after which the piston has (to 0.1 %) stopped: the crest leaves at lambda/c."""
        return 2.0 * (self.lam + self.stroke) / self.celerity

    def position(self, t: float) -> float:
        """Piston displacement X(t) (m), by Newton's method on the implicit relation."""
        a = self.height / (self.k * self.depth)
        k, c, lam = self.k, self.celerity, self.lam
        x = 0.0 if t <= 0.0 else min(self.stroke, max(0.0, c * t - lam) + a * math.tanh(k * lam))
        for _ in range(50):
            th = math.tanh(k * (c * t - x - lam))
            g = x - a * (th + math.tanh(k * lam))
            dg = 1.0 + a * k * (1.0 - th * th)
            dx = g / dg
            x -= dx
            if abs(dx) < 1e-15:
                break
        return x

    def surface(self, t: float) -> float:
        """Elevation eta at the paddle, H sech^2(k (c t - X - lambda))."""
        s = 1.0 / math.cosh(self.k * (self.celerity * t - self.position(t) - self.lam))
        return self.height * s * s

    def velocity(self, t: float) -> float:
        """dX/dt = c eta / (h + eta)."""
        eta = self.surface(t)
        return self.celerity * eta / (self.depth + eta)


@dataclass(frozen=True)
class ImpulsivePiston:
    """A piston that starts at full speed with no ramp: u = speed for 0 <= t < duration,
    then at rest (a hard case: an impulsive start sends a pressure wave through the fluid)."""

    speed: float  # m/s
    duration: float  # s

    @property
    def stroke(self) -> float:
        return self.speed * self.duration

    def position(self, t: float) -> float:
        return self.speed * min(max(t, 0.0), self.duration)

    def velocity(self, t: float) -> float:
        return self.speed if 0.0 <= t < self.duration else 0.0
