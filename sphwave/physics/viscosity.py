"""Viscous terms of the momentum equation, per particle pair (a, b).

`LaminarViscosity` (Morris et al. 1997 / Lo & Shao 2002; seed Eq. 8):
    dv_a/dt += sum_b m_b 4 nu (r_ab . grad_a W_ab) / ((rho_a + rho_b)(|r_ab|^2 + eta^2)) v_ab
`MonaghanArtificialViscosity` (Monaghan 1992), for approaching pairs (v_ab . r_ab < 0):
    dv_a/dt -= sum_b m_b Pi_ab grad_a W_ab,  Pi_ab = -alpha c0 mu_ab / rho_bar_ab,
    mu_ab = h v_ab . r_ab / (|r_ab|^2 + eta^2).
Both return the factor that multiplies a vector (v_ab for laminar, grad_a W for artificial).
"""

from __future__ import annotations

from typing import NamedTuple

from numba import njit


class LaminarViscosity(NamedTuple):
    nu: float


class MonaghanArtificialViscosity(NamedTuple):
    alpha: float
    c0: float
    h: float


@njit(cache=True, inline="always")
def laminar_factor(
    visc: LaminarViscosity, mb: float, rho_a: float, rho_b: float, r_dot_gradw: float, r2eta: float
) -> float:
    """Multiplies v_ab."""
    return mb * 4.0 * visc.nu * r_dot_gradw / ((rho_a + rho_b) * r2eta)


@njit(cache=True, inline="always")
def artificial_factor(
    visc: MonaghanArtificialViscosity, mb: float, rho_a: float, rho_b: float, v_dot_r: float,
    r2eta: float,
) -> float:
    """Multiplies grad_a W_ab (to be added to dv_a/dt); zero for receding pairs."""
    if v_dot_r >= 0.0:
        return 0.0
    mu = visc.h * v_dot_r / r2eta
    return mb * visc.alpha * visc.c0 * mu / (0.5 * (rho_a + rho_b))
