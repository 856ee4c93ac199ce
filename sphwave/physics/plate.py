"""Thin-plate visibility: a plate thinner than the kernel support still acts as a wall.

The plate occupies x0 <= x <= x1 around the mid-plane z = zm. Its boundary particles come in
two sets: PLATE_TOP serves the fluid above zm, PLATE_BOTTOM the fluid below. Each set holds
the plate's own rows plus ghost rows beyond the other face, so that the fluid over (or
under) the plate sees a full dynamic-boundary wall (Crespo et al. 2007), ceil(2h/dp) layers
deep, whatever the plate's thickness. The rules:
  - a fluid pair on opposite sides of zm does not interact when both lie over/under the
    plate (x0 <= x <= x1): the plate hides them from each other;
  - each side sees only its own set; the ghosts only from over/under the plate, where they
    take the place of exactly the fluid that is hidden;
  - beside an end, only the plate's own rows (the end face), of one set (PLATE_BOTTOM)
    whatever the fluid's height. Choosing the set by the fluid's side of zm, as before
    2026-12-15, put the fluid row level with a one-row plate (10 ppd) exactly on the switch
    between the two copies: as it vibrated by a fraction of a millimetre the end face's
    density jumped, and in 30 s of still water the particles at the plate's ends burst to
    1.43 % of sqrt(g h) (3 m tank, plate at B; 0.92 % at an end wall with one copy).
Fluid beside an end sees all fluid, so within one kernel support of an end the fluid over
the plate still sees the fluid beside the end below it (the flow turns round the end there).
An earlier rule, a line-of-sight test on the segment between the two points, left holes
in the kernel support near the ends (the hidden fluid and the ghosts did not match) and
drove 10-20 % of sqrt(g h) of spurious current in still water; this rule keeps still water
at B as quiet as without a plate (tests/test_plate.py). It costs a few flops per pair and
is compiled out when the scene has no plate.
"""

from __future__ import annotations

from typing import NamedTuple

from sphwave.jit import pair_term
from sphwave.particles import FLUID, PLATE_BOTTOM, PLATE_TOP


class ThinPlate(NamedTuple):
    x0: float
    x1: float
    zm: float  # mid-plane height
    z_lo: float  # the lowest and highest layers of the plate itself (the first layers of
    z_hi: float  # the bottom and top sets)


@pair_term
def visible(plate: ThinPlate | None, xa: float, za: float, xb: float, zb: float,
            kind_b: int) -> bool:
    """Whether point/particle a (fluid or a probe point) sees particle b of kind kind_b;
    always, when there is no thin plate (None)."""
    if plate is None:
        return True
    over_a = xa >= plate.x0 and xa <= plate.x1
    if kind_b == PLATE_TOP or kind_b == PLATE_BOTTOM:
        own = zb >= plate.z_lo and zb <= plate.z_hi
        if not over_a:  # beside an end: the plate's own rows, one copy whatever za
            return own and kind_b == PLATE_BOTTOM
        if (za > plate.zm) != (kind_b == PLATE_TOP):
            return False  # each side sees only its own set
        return True  # the plate itself, and the ghosts for the fluid hidden below (above)
    if kind_b != FLUID:
        return True
    if (za - plate.zm) * (zb - plate.zm) >= 0.0:
        return True
    return not (over_a and xb >= plate.x0 and xb <= plate.x1)
