"""Density diffusion (delta-SPH) of Molteni & Colagrossi (2009), fluid-fluid pairs only:

    drho_a/dt += delta h c0 sum_b 2 (rho_b - rho_a - rho^H_ba) (r_ba . grad_a W_ab)
                 / (|r_ab|^2 + eta^2) V_b

so that a particle denser than its neighbours loses density (a discrete Laplacian of rho).
`density_diffusion = "molteni"` is the original, rho^H = 0. It diffuses the hydrostatic density
gradient too, wherever the kernel is cut (at the bed and the surface): measured in the 18 m flume
with the ghost-node walls, the fluid sank into the bed (-128 J/m of potential energy in 2 s).
`"fourtakas"` subtracts the hydrostatic part (Fourtakas et al. 2019, Comput. Fluids 190,
346-361), so that only the dynamic density is diffused and still water is left alone. Here
rho^H_ba = rho^H(z_b) - rho^H(z_a) = (rho g / c^2) (z_a - z_b), the hydrostatic balance
dp/dz = -rho g through the Tait EOS (c^2 = c0^2 (rho/rho0)^(gamma-1)) at the pair's mean
density: (rho g / c^2) = (rho0 g / c0^2) (rho/rho0)^(2-gamma).
"""

from __future__ import annotations

from typing import NamedTuple

from sphwave.jit import pair_term, typed


class MolteniColagrossi(NamedTuple):
    delta: float
    h: float
    c0: float


class FourtakasCorrection(NamedTuple):
    """The hydrostatic part that `"fourtakas"` leaves out of the diffusion (None: the
    original Molteni-Colagrossi term). Its own effect, not a flag of the diffusion, so that
    the original term compiles without its power function: the loop then vectorises."""

    drho_dz: float  # rho0 g / c0^2
    rho0: float = 1000.0
    gamma: float = 7.0


@pair_term
def molteni_colagrossi_term(diff: MolteniColagrossi | None, hydro: FourtakasCorrection | None,
                            rho_a: float, rho_b: float, dz: float, vol_b: float,
                            r_dot_gradw: float, inv_r2eta: float) -> float:
    """The diffusion term of the fluid pair (a, b) in drho_a/dt; 0 without the effect (and
    x + 0 folds away: jit.FASTMATH has nsz). `inv_r2eta` is 1 / (|r_ab|^2 + eta^2)."""
    if diff is None:
        return typed(rho_a, 0.0)
    # r_ab . grad_a W < 0, so (rho_a - rho_b) * it pulls rho_a towards rho_b; dz = z_a - z_b,
    # and a hydrostatic rho_a - rho_b = -drho_dz dz gives no diffusion.
    dyn = rho_a - rho_b
    if hydro is not None:
        mean = typed(rho_a, 0.5) * (rho_a + rho_b) / hydro.rho0
        dyn += hydro.drho_dz * mean ** (typed(rho_a, 2.0) - hydro.gamma) * dz
    return diff.delta * diff.h * diff.c0 * typed(rho_a, 2.0) * dyn * r_dot_gradw * inv_r2eta * vol_b
