"""Thin-plate visibility: a plate thinner than the kernel support still acts as a wall.

The plate occupies x0 <= x <= x1 around the mid-plane z = zm. Its boundary particles come in
two sets: PLATE_TOP particles serve the fluid above zm, PLATE_BOTTOM the fluid below, each set
nl layers deep (nl = ceil(2h / dp)) whatever the plate thickness, so each side sees a full
dynamic-boundary wall (Crespo et al. 2007). A pair of points interacts only if it is
"visible": two fluid points whose segment crosses the mid-plane within [x0, x1] do not
interact, and over or under the plate a plate particle is seen only from its own side;
beside the plate's ends only the particles within the plate's own thickness are seen (the
layers each set adds beyond the other face would otherwise hang off the ends as one-sided
walls and drive a spurious jet down the ends). This is a line-of-sight test against the
plate, in the spirit of the visibility criterion used for thin walls in SPH (e.g.
Belytschko et al. 1996 for cracks); it costs a few flops per pair and is compiled out
when the scene has no plate.
"""

from __future__ import annotations

from typing import NamedTuple

from numba import njit

from sphwave.particles import FLUID, PLATE_BOTTOM, PLATE_TOP


class ThinPlate(NamedTuple):
    x0: float
    x1: float
    zm: float  # mid-plane height
    z_lo: float  # the lowest and highest layers of the plate itself (the first layers of
    z_hi: float  # the bottom and top sets)


@njit(cache=True, inline="always")
def visible(plate: ThinPlate, xa: float, za: float, xb: float, zb: float, kind_b: int) -> bool:
    """Whether point/particle a (fluid or a probe point) sees particle b of kind kind_b."""
    if kind_b == PLATE_TOP or kind_b == PLATE_BOTTOM:
        if xa < plate.x0 or xa > plate.x1:
            # Beside an end: only the plate's own particles (its upper half from the top
            # set, its lower half from the bottom set), not the layers each set adds beyond
            # the other face - those would hang off the end as a one-sided wall.
            if kind_b == PLATE_TOP:
                return zb >= plate.zm and zb <= plate.z_hi
            return zb < plate.zm and zb >= plate.z_lo
        return (za > plate.zm) == (kind_b == PLATE_TOP)
    if kind_b != FLUID:
        return True
    if (za - plate.zm) * (zb - plate.zm) >= 0.0:
        return True
    xc = xa + (plate.zm - za) / (zb - za) * (xb - xa)
    return xc < plate.x0 or xc > plate.x1
