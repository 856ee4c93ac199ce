"""Density filters applied to the fluid every N steps (seed Sec. 1; Colagrossi & Landrini 2003).

`MLSFilter` (first-order moving least squares, Dilts 1999):
    rho_a = sum_b m_b W^MLS_ab,  W^MLS_ab = (beta0 + beta1 (x_a - x_b) + beta2 (z_a - z_b)) W_ab,
    beta = A^-1 (1, 0, 0),  A = sum_b W_ab V_b [1, x_ab, z_ab]^T [1, x_ab, z_ab],
which reproduces a linear density field exactly (physics/mls.py). Where A is near singular (too few
neighbours), the zeroth-order `ShepardFilter` is used:  rho_a = sum_b m_b W_ab / sum_b V_b W_ab.
Sums run over fluid and boundary neighbours, the particle itself included.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

from sphwave.jit import parallel_loop
from sphwave.kernels import Kernel, kernel_w
from sphwave.neighbors import Neighbours, column_range
from sphwave.particles import FLUID
from sphwave.physics.mls import NO_MOMENTS, add_moments, mls_value
from sphwave.physics.plate import visible


class MLSFilter(NamedTuple):
    every: int


class ShepardFilter(NamedTuple):
    every: int


@parallel_loop()
def filter_density(pos, rho, mass, kind, nbrs: Neighbours, kern: Kernel, mls: bool, plate,
                   out):
    """Filtered density of every fluid particle into `out` (boundaries copied)."""
    for a in prange(pos.shape[0]):
        out[a] = filtered_one(a, pos, rho, mass, kind, nbrs.cell, nbrs.cell_start, nbrs.nx,
                              nbrs.nz, kern, mls, plate)


@njit(cache=True, inline="always")
def filtered_one(a, pos, rho, mass, kind, cell, cell_start, nx, nz, kern: Kernel, mls: bool,
                 plate) -> float:
    """Particle a's filtered density (its own for a boundary particle); the CPU loop above
    and the GPU kernel (cuda/densities.py) both call it."""
    if kind[a] != FLUID:
        return rho[a]
    supp2 = 4.0 * kern.h * kern.h
    xa = pos[a, 0]
    za = pos[a, 1]
    m = NO_MOMENTS  # A and s = sum m W (1, x_ab, z_ab)
    for dcol in range(-1, 2):
        lo, hi = column_range(cell_start, cell[a], dcol, nx, nz)
        for b in range(lo, hi):
            dx = xa - pos[b, 0]
            dz = za - pos[b, 1]
            r2 = dx * dx + dz * dz
            if r2 >= supp2:
                continue
            if not visible(plate, xa, za, pos[b, 0], pos[b, 1], kind[b]):
                continue
            mw = mass[b] * kernel_w(kern, np.sqrt(r2))
            m = add_moments(m, mw / rho[b], mw, dx, dz)
    return mls_value(m) if mls else m[6] / m[0]
