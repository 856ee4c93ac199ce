"""A damping zone that absorbs the waves at the flume's far end (the damping zones of
DualSPHysics: Altomare et al. 2017, Coastal Eng. 127, 37-54, Sect. 2.3).

After each step the fluid's velocities in x0 <= x <= x1 relax towards rest,

    v <- v exp(-beta f(x) dt),   f(x) = ((x - x0) / (x1 - x0))^2,

so that the damping grows smoothly from nothing at x0 (a sudden change would reflect the
wave) to beta at x1. Only velocities change: the still water at rest is a fixed point, and
its level does not move. exp() keeps the factor in (0, 1] for any beta dt.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

from sphwave.jit import parallel_loop
from sphwave.particles import FLUID


class DampingZone(NamedTuple):
    x0: float  # where it starts (m)
    x1: float  # where it is strongest (m)
    beta: float  # the relaxation rate at x1 (1/s)


@parallel_loop()
def damp_velocities(pos: np.ndarray, vel: np.ndarray, kind: np.ndarray, zone: DampingZone,
                    dt: float) -> None:
    """v <- v exp(-beta f(x) dt) for the fluid in the zone (f = 1 beyond x1)."""
    for i in prange(pos.shape[0]):
        damp_one(i, pos, vel, kind, zone, dt)


@njit(cache=True, inline="always")
def damp_one(i, pos, vel, kind, zone: DampingZone, dt: float) -> None:
    """Particle i's relaxation (the CPU loop above and the GPU solver, cuda/solver.py)."""
    x = pos[i, 0]
    if kind[i] != FLUID or x <= zone.x0:
        return
    s = min((x - zone.x0) / (zone.x1 - zone.x0), 1.0)
    factor = np.exp(-zone.beta * s * s * dt)
    vel[i, 0] *= factor
    vel[i, 1] *= factor
