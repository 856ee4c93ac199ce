"""Viscous terms of the momentum equation, per particle pair (a, b).

`LaminarViscosity` (Morris et al. 1997 / Lo & Shao 2002; seed Eq. 8):
    dv_a/dt += sum_b m_b 4 nu (r_ab . grad_a W_ab) / ((rho_a + rho_b)(|r_ab|^2 + eta^2)) v_ab
`MonaghanArtificialViscosity` (Monaghan 1992), for approaching pairs (v_ab . r_ab < 0):
    dv_a/dt -= sum_b m_b Pi_ab grad_a W_ab,  Pi_ab = -alpha c0 mu_ab / rho_bar_ab,
    mu_ab = h v_ab . r_ab / (|r_ab|^2 + eta^2).
Each term takes the effect, or None: then it leaves the accumulator as it is, and the effect
is compiled out (sphwave/jit.py).
"""

from __future__ import annotations

from typing import NamedTuple

from sphwave.jit import pair_term, typed


class LaminarViscosity(NamedTuple):
    nu: float


class MonaghanArtificialViscosity(NamedTuple):
    alpha: float
    c0: float
    h: float


@pair_term
def laminar_term(visc: LaminarViscosity | None, ax: float, az: float, mb: float,
                 inv_rho_sum: float, r_dot_gradw: float, inv_r2eta: float, du: float,
                 dw: float) -> tuple[float, float]:
    """(ax, az) plus the laminar term, factor * v_ab; `inv_rho_sum` is 1 / (rho_a + rho_b)
    and `inv_r2eta` 1 / (|r_ab|^2 + eta^2) (the loop shares one division among the terms)."""
    if visc is None:
        return ax, az
    lf = mb * typed(mb, 4.0) * visc.nu * r_dot_gradw * inv_rho_sum * inv_r2eta
    return ax + lf * du, az + lf * dw


@pair_term
def artificial_term(visc: MonaghanArtificialViscosity | None, mb: float, inv_rho_sum: float,
                    v_dot_r: float, inv_r2eta: float) -> float:
    """Monaghan's -m_b Pi_ab, to be added to the factor of grad_a W_ab in dv_a/dt; 0 for
    receding pairs and without the effect (x + 0 folds away: jit.FASTMATH has nsz).
    1 / rho_bar_ab = 2 inv_rho_sum."""
    zero = typed(mb, 0.0)
    if visc is None:
        return zero
    mu = visc.h * v_dot_r * inv_r2eta
    return mb * visc.alpha * visc.c0 * mu * typed(mb, 2.0) * inv_rho_sum if v_dot_r < zero else zero
