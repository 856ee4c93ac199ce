"""The pair loop: continuity (seed Eq. 10) and momentum (seed Eq. 9) rates for every particle.

Gather form: each particle sums over its own neighbours and writes only its own rates, so the
`prange` loop has no data races (every pair is visited twice, once from each side).

Fluid a, neighbour b (fluid or boundary):
    drho_a/dt = sum_b m_b v_ab . grad_a W_ab                         (+ density diffusion)
    dv_a/dt   = -sum_b m_b (p_a/rho_a^2 + p_b/rho_b^2) grad_a W_ab + g (+ viscosity)
                (+ the Lennard-Jones force from the boundary kinds that have it)
Boundary a (dynamic boundary particles, Crespo et al. 2007): only drho_a/dt, from fluid b
(with ModifiedDBC most wall densities are then reset from their ghost nodes: physics/boundary.py).
The effects come in one `Scheme` and the boundaries' rules in one `Solids` (scheme.py); each
pair term lives in its effect's module and returns its accumulator untouched when the effect
is None, so an effect the scene does not name is compiled out (jit.py).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

from sphwave.jit import FASTMATH
from sphwave.kernels import Kernel, kernel_dwdr_over_r
from sphwave.neighbors import Neighbours, row_range
from sphwave.particles import FLUID
from sphwave.physics.diffusion import molteni_colagrossi_term
from sphwave.physics.plate import visible
from sphwave.physics.repulsion import repulsion_term
from sphwave.physics.viscosity import artificial_term, laminar_term
from sphwave.physics.xsph import xsph_term
from sphwave.scheme import Scheme, Solids


class Rates(NamedTuple):
    """The loop's outputs: acc (n, 2), drho (n), xsph (n, 2) and visc_rate (n), the largest
    |h v_ab . r_ab / (r^2 + eta^2)| of each particle, for the time-step rule."""

    acc: np.ndarray
    drho: np.ndarray
    xsph: np.ndarray
    visc_rate: np.ndarray


def compute_rates(pos, vel, rho, press, mass, kind, nbrs: Neighbours, kern: Kernel,
                  scheme: Scheme, solids: Solids, out: Rates) -> None:
    """Fill `out` with the rates of every particle (see the module docstring). The compiled
    loop takes the scheme's and the solids' members one by one: a Numba `prange` loop cannot
    take a tuple of tuples (jit.py)."""
    _pair_loop(pos, vel, rho, press, mass, kind, *nbrs, kern, scheme.gravity, scheme.laminar,
               scheme.artificial, scheme.diffusion, scheme.xsph, scheme.repulsion, solids.plate,
               *out)


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def _pair_loop(pos, vel, rho, press, mass, kind, cell, cell_start, nx, nz, kern: Kernel,
               gravity, laminar, artificial, diffusion, xsph, repulsion, plate, acc, drho,
               xsph_vel, visc_rate):
    n = pos.shape[0]
    h = kern.h
    supp2 = 4.0 * h * h
    eta2 = 0.01 * h * h
    for a in prange(n):
        xa = pos[a, 0]
        za = pos[a, 1]
        ua = vel[a, 0]
        wa = vel[a, 1]
        rho_a = rho[a]
        pa_r2 = press[a] / (rho_a * rho_a)
        fluid_a = kind[a] == FLUID
        ax = 0.0
        az = 0.0
        dr = 0.0
        xu = 0.0
        xw = 0.0
        vmax = 0.0
        for drow in range(-1, 2):
            lo, hi = row_range(cell_start, cell[a], drow, nx, nz)
            for b in range(lo, hi):
                if b == a:
                    continue
                fluid_b = kind[b] == FLUID
                if not fluid_a and not fluid_b:
                    continue
                dx = xa - pos[b, 0]
                dz = za - pos[b, 1]
                r2 = dx * dx + dz * dz
                if r2 >= supp2:
                    continue
                if fluid_a:
                    if not visible(plate, xa, za, pos[b, 0], pos[b, 1], kind[b]):
                        continue
                elif not visible(plate, pos[b, 0], pos[b, 1], xa, za, kind[a]):
                    continue
                r = np.sqrt(r2)
                f = kernel_dwdr_over_r(kern, r)
                gx = f * dx
                gz = f * dz
                du = ua - vel[b, 0]
                dw = wa - vel[b, 1]
                mb = mass[b]
                dr += mb * (du * gx + dw * gz)
                if not fluid_a:
                    continue
                rho_b = rho[b]
                r2eta = r2 + eta2
                v_dot_r = du * dx + dw * dz
                vr = abs(h * v_dot_r / r2eta)
                if vr > vmax:
                    vmax = vr
                pf = -mb * (pa_r2 + press[b] / (rho_b * rho_b))
                pf += artificial_term(artificial, mb, rho_a, rho_b, v_dot_r, r2eta)
                ax += pf * gx
                az += pf * gz
                ax, az = repulsion_term(repulsion, ax, az, kind[b], r2, dx, dz)
                ax, az = laminar_term(laminar, ax, az, mb, rho_a, rho_b,
                                      dx * gx + dz * gz, r2eta, du, dw)
                if fluid_b:
                    dr += molteni_colagrossi_term(diffusion, rho_a, rho_b, dz, mb / rho_b,
                                                  dx * gx + dz * gz, r2eta)
                    xu, xw = xsph_term(xsph, xu, xw, mb, rho_a, rho_b, kern, r, du, dw)
        drho[a] = dr
        visc_rate[a] = vmax
        if fluid_a:
            acc[a, 0] = ax
            acc[a, 1] = az - gravity
            xsph_vel[a, 0] = xu
            xsph_vel[a, 1] = xw
        else:
            acc[a, 0] = 0.0
            acc[a, 1] = 0.0
            xsph_vel[a, 0] = 0.0
            xsph_vel[a, 1] = 0.0
