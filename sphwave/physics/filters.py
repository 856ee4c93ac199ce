"""Density filters applied to the fluid every N steps (seed Sec. 1; Colagrossi & Landrini 2003).

`MLSFilter` (first-order moving least squares, Dilts 1999):
    rho_a = sum_b m_b W^MLS_ab,  W^MLS_ab = (beta0 + beta1 (x_a - x_b) + beta2 (z_a - z_b)) W_ab,
    beta = A^-1 (1, 0, 0),  A = sum_b W_ab V_b [1, x_ab, z_ab]^T [1, x_ab, z_ab],
which reproduces a linear density field exactly. Where A is near singular (too few
neighbours), the zeroth-order `ShepardFilter` is used:  rho_a = sum_b m_b W_ab / sum_b V_b W_ab.
Sums run over fluid and boundary neighbours, the particle itself included.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

from sphwave.kernels import Kernel, kernel_w
from sphwave.neighbors import row_range
from sphwave.particles import FLUID
from sphwave.physics.plate import visible


class MLSFilter(NamedTuple):
    every: int


class ShepardFilter(NamedTuple):
    every: int


@njit(cache=True, parallel=True)
def filter_density(pos, rho, mass, kind, cell, cell_start, nx, nz, kern: Kernel, mls: bool,
                   plate, out):
    """Filtered density of every fluid particle into `out` (boundaries copied)."""
    n = pos.shape[0]
    supp2 = 4.0 * kern.h * kern.h
    for a in prange(n):
        if kind[a] != FLUID:
            out[a] = rho[a]
            continue
        xa = pos[a, 0]
        za = pos[a, 1]
        a00 = a01 = a02 = a11 = a12 = a22 = 0.0
        s0 = s1 = s2 = 0.0  # sum m W (1, x_ab, z_ab)
        for drow in range(-1, 2):
            lo, hi = row_range(cell_start, cell[a], drow, nx, nz)
            for b in range(lo, hi):
                dx = xa - pos[b, 0]
                dz = za - pos[b, 1]
                r2 = dx * dx + dz * dz
                if r2 >= supp2:
                    continue
                if plate is not None and not visible(plate, xa, za, pos[b, 0], pos[b, 1],
                                                     kind[b]):
                    continue
                w = kernel_w(kern, np.sqrt(r2))
                mw = mass[b] * w
                vw = mw / rho[b]
                a00 += vw
                a01 += vw * dx
                a02 += vw * dz
                a11 += vw * dx * dx
                a12 += vw * dx * dz
                a22 += vw * dz * dz
                s0 += mw
                s1 += mw * dx
                s2 += mw * dz
        out[a] = mls_value(a00, a01, a02, a11, a12, a22, s0, s1, s2) if mls else s0 / a00


@njit(cache=True, inline="always")
def mls_value(a00, a01, a02, a11, a12, a22, s0, s1, s2):
    """beta . s with beta = A^-1 e0 (first-order MLS, A symmetric 3x3, by cofactors); the
    Shepard value s0 / a00 where A is near singular."""
    c00 = a11 * a22 - a12 * a12
    c01 = a02 * a12 - a01 * a22
    c02 = a01 * a12 - a02 * a11
    det = a00 * c00 + a01 * c01 + a02 * c02
    if abs(det) > 1e-6 * abs(a00 * (a11 * a22 + 1e-300)):
        return (c00 * s0 + c01 * s1 + c02 * s2) / det
    return s0 / a00
