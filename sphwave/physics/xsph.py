"""XSPH velocity correction (Monaghan 1989; seed Eq. 13), fluid-fluid pairs only:

    dr_a/dt = v_a + eps sum_b m_b / rho_bar_ab (v_b - v_a) W_ab,  rho_bar_ab = (rho_a + rho_b)/2.
"""

from __future__ import annotations

from typing import NamedTuple

from sphwave.jit import pair_term, typed


class XSPH(NamedTuple):
    eps: float


@pair_term
def xsph_term(xsph: XSPH | None, xu: float, xw: float, mb: float, inv_rho_sum: float, w: float,
              du: float, dw: float) -> tuple[float, float]:
    """(xu, xw) plus the XSPH correction of the fluid pair, factor * (v_b - v_a), with
    w = W_ab and 1 / rho_bar_ab = 2 inv_rho_sum."""
    if xsph is None:
        return xu, xw
    xf = xsph.eps * mb * w * typed(mb, 2.0) * inv_rho_sum
    return xu - xf * du, xw - xf * dw
