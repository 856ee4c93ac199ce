"""`LennardJonesRepulsion` (Monaghan 1994, J. Comput. Phys. 110, Sec. 4): a short-range force
from the thin plate's particles that keeps fluid out of a knife-edge end.

A dynamic boundary repels by the pressure its particles build up as fluid compresses them;
the end of a plate one or two particles thick has too few particles to build it, and a wave
pressing on the end pushes fluid into it. Within r0 = dp of a plate particle (closer than
the lattice spacing, so still water never feels it) the fluid gets

    dv_a/dt += D [(r0/r)^12 - (r0/r)^4] x_ab / r^2,    D = 5 g d  (d the still-water depth),

Monaghan's choice of D (the square of the largest speed in the flow).
"""

from __future__ import annotations

from typing import NamedTuple

from numba import njit


class LennardJonesRepulsion(NamedTuple):
    r0: float  # range (m)
    d: float  # strength (m^2/s^2)


@njit(cache=True, inline="always")
def repulsion_factor(rep: LennardJonesRepulsion, r2: float) -> float:
    """Multiplies x_ab (zero at and beyond r0)."""
    if r2 >= rep.r0 * rep.r0:
        return 0.0
    q2 = rep.r0 * rep.r0 / r2
    q4 = q2 * q2
    return rep.d * (q4 * q4 * q4 - q4) / r2
