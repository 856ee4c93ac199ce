"""XSPH velocity correction (Monaghan 1989; seed Eq. 13), fluid-fluid pairs only:

    dr_a/dt = v_a + eps sum_b m_b / rho_bar_ab (v_b - v_a) W_ab,  rho_bar_ab = (rho_a + rho_b)/2.
"""

from __future__ import annotations

from typing import NamedTuple

from numba import njit


class XSPH(NamedTuple):
    eps: float


@njit(cache=True, inline="always")
def xsph_factor(xsph: XSPH, mb: float, rho_a: float, rho_b: float, w: float) -> float:
    """Multiplies (v_b - v_a)."""
    return xsph.eps * mb * w / (0.5 * (rho_a + rho_b))
