"""Density diffusion (delta-SPH) of Molteni & Colagrossi (2009), fluid-fluid pairs only:

    drho_a/dt += delta h c0 sum_b 2 (rho_b - rho_a) (r_ba . grad_a W_ab) / (|r_ab|^2 + eta^2) V_b
so that a particle denser than its neighbours loses density (a discrete Laplacian of rho).
"""

from __future__ import annotations

from typing import NamedTuple

from numba import njit


class MolteniColagrossi(NamedTuple):
    delta: float
    h: float
    c0: float


@njit(cache=True, inline="always")
def molteni_colagrossi_term(
    diff: MolteniColagrossi, rho_a: float, rho_b: float, vol_b: float, r_dot_gradw: float,
    r2eta: float,
) -> float:
    # r_ab . grad_a W < 0, so (rho_a - rho_b) * it pulls rho_a towards rho_b.
    return diff.delta * diff.h * diff.c0 * 2.0 * (rho_a - rho_b) * r_dot_gradw / r2eta * vol_b
