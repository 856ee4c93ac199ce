"""Tait equation of state (Batchelor 1967; Monaghan 1994), seed Sec. 2:

    p = B [(rho / rho0)^gamma - 1],   B = c0^2 rho0 / gamma,   c0 = coefsound sqrt(g depth).

Its elastic energy per unit mass, e(rho) = int_rho0^rho p / rho'^2 drho' (de = p drho / rho^2,
the work of compression), is

    e = (B / rho0) [((rho / rho0)^(gamma - 1) - 1) / (gamma - 1) + rho0 / rho - 1].

With the momentum equation's p_a/rho_a^2 + p_b/rho_b^2 and the continuity equation used here,
kinetic + potential + sum m e(rho) over every particle (fluid and walls) is what the
continuous-time SPH equations conserve (Monaghan 2005, Sec. 3.3).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

from sphwave.jit import parallel_loop


class TaitEOS(NamedTuple):
    rho0: float
    c0: float
    gamma: float

    @property
    def b(self) -> float:
        return self.c0 * self.c0 * self.rho0 / self.gamma

    def density_at_pressure(self, p: np.ndarray | float) -> np.ndarray | float:
        """Inverse of the EOS: the density that gives pressure p (hydrostatic set-up)."""
        return self.rho0 * (1.0 + np.asarray(p) / self.b) ** (1.0 / self.gamma)

    def elastic_energy(self, rho: np.ndarray) -> np.ndarray:
        """e(rho) in J/kg (above): >= 0, zero at rho0."""
        r = np.asarray(rho) / self.rho0
        g1 = self.gamma - 1.0
        return self.b / self.rho0 * ((r ** g1 - 1.0) / g1 + 1.0 / r - 1.0)


@parallel_loop()
def tait_pressure(eos: TaitEOS, rho: np.ndarray, out: np.ndarray) -> None:
    b = eos.c0 * eos.c0 * eos.rho0 / eos.gamma
    inv = 1.0 / eos.rho0
    if eos.gamma == 7.0:  # the usual exponent by three products: pow() is 5x dearer
        for i in prange(rho.shape[0]):
            out[i] = tait7(b, inv, rho[i])
    else:
        for i in prange(rho.shape[0]):
            out[i] = tait(b, inv, eos.gamma, rho[i])


# one particle's pressure, for the loop above and the GPU kernel (cuda/integrate.py)


@njit(cache=True, inline="always")
def tait7(b: float, inv_rho0: float, rho: float) -> float:
    """B [(rho / rho0)^7 - 1] by three products."""
    r = rho * inv_rho0
    r2 = r * r
    return b * (r2 * r2 * r2 * r - 1.0)


@njit(cache=True, inline="always")
def tait(b: float, inv_rho0: float, gamma: float, rho: float) -> float:
    return b * ((rho * inv_rho0) ** gamma - 1.0)
