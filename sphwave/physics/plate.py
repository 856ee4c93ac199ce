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
    whatever the fluid's height: a fluid row level with the plate never switches between
    two copies of the end face.
Fluid beside an end sees all fluid, so within one kernel support of an end the fluid over
the plate still sees the fluid beside the end below it (the flow turns round the end there).
With these rules still water at B is as quiet as without a plate (tests/test_plate.py; the
rules tried before them and what they did: docs/notebook.md, "The thin plate's rules"). It
costs a few flops per pair and is compiled out when the scene has no plate.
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


# a point's zone: beside the plate (or no plate), over it and above its mid-plane, or below
BESIDE, ABOVE, BELOW = 0, 1, 2
ALL_ZONES = 0b111


@pair_term
def zone(plate: ThinPlate | None, x: float, z: float) -> int:
    """Where a point (fluid particle or probe point) is relative to the thin plate."""
    if plate is None or x < plate.x0 or x > plate.x1:
        return BESIDE
    return ABOVE if z > plate.zm else BELOW


@pair_term
def seen_from(plate: ThinPlate | None, x: float, z: float, kind: int) -> int:
    """The zones from which a particle of `kind` at (x, z) is seen, bit z for zone z: the
    rules above, decided once per particle so that a pair costs a shift and a mask."""
    if plate is None:
        return ALL_ZONES
    if kind == PLATE_TOP or kind == PLATE_BOTTOM:
        own = z >= plate.z_lo and z <= plate.z_hi
        mine = 1 << (ABOVE if kind == PLATE_TOP else BELOW)  # each side sees only its set
        if kind == PLATE_BOTTOM and own:
            mine |= 1 << BESIDE  # beside an end: the plate's own rows, one copy
        return mine
    if kind != FLUID:
        return ALL_ZONES
    z_b = zone(plate, x, z)  # fluid over the plate is hidden from the other side's fluid
    if z_b == ABOVE:
        return ALL_ZONES & ~(1 << BELOW)
    if z_b == BELOW:
        return ALL_ZONES & ~(1 << ABOVE)
    return ALL_ZONES


@pair_term
def seen_weight(plate: ThinPlate | None, seen_b: int, zone_a: int) -> float:
    """1.0 where a particle seen from the zones `seen_b` is seen from zone `zone_a`, else 0.0
    (the pair loop's factor); 1.0 without a thin plate."""
    if plate is None:
        return 1.0
    return 1.0 if (seen_b >> zone_a) & 1 == 1 else 0.0


@pair_term
def visible(plate: ThinPlate | None, xa: float, za: float, xb: float, zb: float,
            kind_b: int) -> bool:
    """Whether point/particle a (fluid or a probe point) sees particle b of kind kind_b;
    always, when there is no thin plate (None)."""
    if plate is None:
        return True
    return (seen_from(plate, xb, zb, kind_b) >> zone(plate, xa, za)) & 1 == 1
