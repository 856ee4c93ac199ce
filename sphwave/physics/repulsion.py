"""`LennardJonesRepulsion` (Monaghan 1994, J. Comput. Phys. 110, Sec. 4): a short-range force
from boundary particles that keeps fluid out of a solid where the dynamic boundary's pressure
cannot.

A dynamic boundary repels by the pressure its particles build up as fluid compresses them.
Two places where that is too weak or too slow (measured, docs/method.md):
  - the end of a thin plate one or two particles thick, with too few particles to build it
    (`physics.plate_repulsion`, on by default);
  - a piston that starts or stops impulsively and the bed at its foot: the water hammer
    pushes the first fluid rows to within 0.4 dp of the piston, and the walls, clamped at
    rho0 while the fluid at the stopped piston is in tension, have lost their hydrostatic
    density when it presses on them again (`physics.wall_repulsion`: bed, end wall, piston).
Within r0 of a particle of those kinds, r0 = `physics.repulsion_range` spacings (default 1:
closer than the lattice spacing, so still water on its lattice never feels it; 0.75 for the
draining film of cases/solitary_wall.toml, which a full-range force holds off the wall) the
fluid gets

    dv_a/dt += D [(r0/r)^12 - (r0/r)^4] x_ab / r^2,    D = 5 g d  (d the still-water depth),

Monaghan's choice of D (the square of the largest speed in the flow).

With `physics.piston_repulsion = "lennard_jones+foot"` the bed within one kernel support of a
moving piston's stroke repels as well, and the rest of the bed does not: at 35 particles per
depth the regular wave's piston squeezed fluid into the bed in the corner of its face (the
watchdog stopped the run at 18.8 s), while the force from the whole bed brakes the orbital
flow along it (H 0.92 of the target three wave lengths on; docs/notebook.md, 2026-12-22).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from sphwave.jit import pair_term, typed


class LennardJonesRepulsion(NamedTuple):
    r0: float  # range (m)
    d: float  # strength (m^2/s^2)
    kinds: int  # bit k set: particles of kind k repel (particles.py; never FLUID, bit 0)
    # the bed's particles (FIXED) with x below this repel too: the piston's foot
    # (`physics.piston_repulsion = "lennard_jones+foot"`, Piston.foot_end); -inf: none
    foot_x: float = -math.inf


@pair_term
def repulsion_term(rep: LennardJonesRepulsion | None, ax: float, az: float, repels_b: float,
                   r2: float, dx: float, dz: float) -> tuple[float, float]:
    """(ax, az) plus the force from particle b when it repels (`repels_b` 1.0, from a kind in
    `rep.kinds` that a sees; 0.0 otherwise): factor * x_ab, zero at and beyond r0."""
    if rep is None:
        return ax, az
    r0sq = rep.r0 * rep.r0
    q2 = r0sq / max(r2, typed(r2, 1e-12) * r0sq)  # (the max: no 1/0 for b = a, which never repels)
    q4 = q2 * q2
    rf = rep.d * (q4 * q4 * q4 - q4) / r2
    rf = rf if r2 < r0sq and repels_b == typed(r2, 1.0) else typed(r2, 0.0)
    return ax + rf * dx, az + rf * dz
