"""Piston wavemakers.

`GoringPiston` (Goring 1978): a piston whose displacement follows the depth-averaged fluid
velocity under a solitary wave, dX/dt = c eta(X, t) / (h + eta(X, t)). For a profile
eta = H sech^2(k (c t - x - lambda)) this integrates exactly, with theta = k (c t - X - lambda)
and dX/dtheta = eta / (k h), to

    X(t) = (H / (k h)) [tanh(k (c t - X - lambda)) + tanh(k lambda)],

solved for X by Newton's method at each call; the stroke is (H / (k h)) (1 + tanh(k lambda)),
2 H / (k h) to 0.05 % at k lambda = 3.8 (the paddle starts at rest), so that the volume it
displaces, h times its stroke, is the wave's, the integral of eta over x, 2 H / k. The seed's
Eq. (16) prints this relation garbled (tanh of X(t) itself, k/h in place of k). The theory
gives k and c:

    "boussinesq" (Goring 1978; the seed's): k = sqrt(3 H / (4 h^3)),   c = sqrt(g (h + H))
    "rayleigh" (Rayleigh 1876, Serre 1953): k = sqrt(3 H / (4 h^2 (h + H))),
                                                                      c = sqrt(g (h + H))
    "kdv" (Korteweg & de Vries 1895):       k = sqrt(3 H / (4 h^3)),   c = sqrt(g h) (1 + H / (2 h))

(the three DualSPHysics offers for its piston, after Clamond & Germain 1999's comparison).
`count` waves leave `spacing` seconds apart: X(t) is the sum of one wave's X(t - i spacing).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

THEORIES = ("boussinesq", "rayleigh", "kdv")


@dataclass(frozen=True)
class GoringPiston:
    height: float  # wave height H (m)
    depth: float  # still-water depth h (m)
    gravity: float = 9.81
    klambda: float = 3.8
    theory: str = "boussinesq"  # THEORIES
    count: int = 1  # waves, one after another
    spacing: float = 0.0  # s between their starts (0: one wave's duration)

    def __post_init__(self) -> None:
        if self.theory not in THEORIES:
            raise ValueError(f"wavemaker.theory = {self.theory!r}: must be one of "
                             f"{', '.join(THEORIES)}")

    @property
    def k(self) -> float:
        h, big = self.depth, self.height
        if self.theory == "rayleigh":
            return math.sqrt(3.0 * big / (4.0 * h * h * (h + big)))
        return math.sqrt(3.0 * big / (4.0 * h**3))

    @property
    def celerity(self) -> float:
        g, h, big = self.gravity, self.depth, self.height
        if self.theory == "kdv":
            return math.sqrt(g * h) * (1.0 + 0.5 * big / h)
        return math.sqrt(g * (h + big))

    @property
    def lam(self) -> float:
        return self.klambda / self.k

    @property
    def wave_stroke(self) -> float:
        """A bound of one wave's stroke, 2 H / (k h) (it travels (1 + tanh(k lambda)) / 2 of
        it, 99.95 % at k lambda = 3.8)."""
        return 2.0 * self.height / (self.k * self.depth)

    @property
    def stroke(self) -> float:
        return self.count * self.wave_stroke

    @property
    def wave_duration(self) -> float:
        """Time after which one wave's paddle has (to 0.1 %) stopped: its crest leaves at
        lambda / c."""
        return 2.0 * (self.lam + self.wave_stroke) / self.celerity

    @property
    def period(self) -> float:
        """Seconds between the waves' starts."""
        return self.spacing if self.spacing > 0.0 else self.wave_duration

    @property
    def duration(self) -> float:
        """Time after which the piston has stopped (to 0.1 %)."""
        return (self.count - 1) * self.period + self.wave_duration

    def _started(self, t: float) -> list[float]:
        """Each wave's own time: the first's is t, a later one's is counted from its start
        (and it stands at X = 0 before it)."""
        return [t] + [t - i * self.period for i in range(1, self.count)
                      if t > i * self.period]

    def _one_position(self, t: float) -> float:
        """One wave's X(t) (m), by Newton's method on the implicit relation."""
        a = self.height / (self.k * self.depth)
        k, c, lam = self.k, self.celerity, self.lam
        x = 0.0 if t <= 0.0 else min(self.wave_stroke,
                                     max(0.0, c * t - lam) + a * math.tanh(k * lam))
        for _ in range(50):
            th = math.tanh(k * (c * t - x - lam))
            g = x - a * (th + math.tanh(k * lam))
            dg = 1.0 + a * k * (1.0 - th * th)
            dx = g / dg
            x -= dx
            if abs(dx) < 1e-15:
                break
        return x

    def _one_surface(self, t: float) -> float:
        s = 1.0 / math.cosh(self.k * (self.celerity * t - self._one_position(t) - self.lam))
        return self.height * s * s

    def position(self, t: float) -> float:
        """Piston displacement X(t) (m), the sum over the waves."""
        return sum(self._one_position(ti) for ti in self._started(t))

    def surface(self, t: float) -> float:
        """Elevation at the paddle, H sech^2(k (c t - X - lambda)) summed over the waves."""
        return sum(self._one_surface(ti) for ti in self._started(t))

    def velocity(self, t: float) -> float:
        """dX/dt = c eta / (h + eta), summed over the waves."""
        u = 0.0
        for ti in self._started(t):
            eta = self._one_surface(ti)
            u += self.celerity * eta / (self.depth + eta)
        return u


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
