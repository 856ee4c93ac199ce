"""Active wave absorption at the paddle: a piston that also cancels the waves coming back.

Linear time-domain absorption (Schaffer & Klopman 2000, J. Waterway Port Coastal Ocean
Eng. 126, 88-97; the principle of DualSPHysics' AWAS, Altomare et al. 2017, Sect. 2.4): a
wave eta_R arriving at the paddle is absorbed when the paddle moves with it, at the
velocity that would make that wave, U = -(omega / m1(kh)) eta_R (theory/linear.py: a
stroke amplitude e makes a = m1 e, in phase with the velocity omega e). In shallow water
omega / m1 -> sqrt(g / h), the classic AWAS gain; here it is taken at the (peak) period,
which is exact for a regular wave. eta_R is the measured surface two kernel supports in
front of the face, minus the wave the paddle means to make there (HarmonicPiston.surface),
delayed by the time a wave coming back takes from there to the face
(callbacks/absorption.py).

The correction is integrated step by step, X = X_target + dX. Two guards keep the paddle
from drifting off its mean position, as every active absorber needs (a steady bias of the
measured surface, a mean set-down, would otherwise make it walk away): eta_R is taken
less its running mean m (dm/dt = (eta_R - m) / tau_m, tau_m = 4 periods: a high-pass
that leaves the period's waves to within 4 %), and dX leaks back, d(dX)/dt = U - dX / tau
(tau = 10 periods, 1.6 % of the correction at the period). dX is held within `reach`
(the bed behind the piston is laid for it). Its state goes into checkpoints (the run's
ActiveAbsorption callback).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

from sphwave.theory.linear import piston_transfer, wavenumber
from sphwave.wavemakers.harmonic import HarmonicPiston

LEAK_PERIODS = 10.0  # tau, in periods: dX's leak back to the mean position
MEAN_PERIODS = 4.0  # tau_m, in periods: the running mean taken off eta_R
REACH = 2.0  # the correction's largest displacement, in the target's travel


@dataclass
class AbsorbingPiston:
    target: HarmonicPiston
    depth: float
    gravity: float
    period: float  # the (peak) period the gain is tuned to
    dx: float = 0.0  # the correction's displacement at t_n (m)
    du: float = 0.0  # its velocity since t_n (m/s)
    t_n: float = 0.0
    mean: float = 0.0  # the running mean of eta_R (m)

    @cached_property
    def _k(self) -> float:
        """The wavenumber at the tuned period, solved once (gain and celerity are read
        every step)."""
        return wavenumber(2.0 * math.pi / self.period, self.depth, self.gravity)

    @property
    def gain(self) -> float:
        """omega / m1(kh) (1/s) at the tuned period."""
        return 2.0 * math.pi / self.period / piston_transfer(self._k * self.depth)

    @property
    def celerity(self) -> float:
        """omega / k (m/s) at the tuned period: how fast a wave coming back travels."""
        return 2.0 * math.pi / self.period / self._k

    @property
    def reach(self) -> float:
        """The most the correction may move the paddle either way: twice the target's own
        travel (a wave reflected whole asks that much, and a standing wave that has begun to
        grow more: held at once the target's travel, the correction saturated against a
        wall, docs/notebook.md)."""
        return REACH * max(self.target.stroke, self.target.back)

    @property
    def stroke(self) -> float:
        return self.target.stroke + self.reach

    @property
    def back(self) -> float:
        return self.target.back + self.reach

    def _offset(self, t: float) -> float:
        return self.dx + self.du * (t - self.t_n)

    def position(self, t: float) -> float:
        return self.target.position(t) + self._offset(t)

    def velocity(self, t: float) -> float:
        return self.target.velocity(t) + self.du

    def correct(self, t: float, eta_reflected: float) -> None:
        """From t on, move with U = -gain (eta_R - m) - dX / tau (held within the reach)."""
        step = t - self.t_n
        self.dx = max(-self.reach, min(self.reach, self._offset(t)))
        self.mean += (eta_reflected - self.mean) * min(1.0, step / (MEAN_PERIODS * self.period))
        self.t_n = t
        self.du = (-self.gain * (eta_reflected - self.mean)
                   - self.dx / (LEAK_PERIODS * self.period))

    def state(self) -> tuple[float, float, float, float]:
        return self.dx, self.du, self.t_n, self.mean

    def restore(self, state) -> None:
        self.dx, self.du, self.t_n, self.mean = (float(v) for v in state)
