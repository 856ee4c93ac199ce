"""Particle kinds and the particle arrays (structure of arrays).

A kind says how the pair loop treats a particle: fluid, a solid's particle that all fluid
sees, or one of the thin plate's two sets, each seen from one side only (physics/plate.py).
What a solid's particles do beyond that (clamped density, ghost nodes, repulsion) is the
rule of the boundary that owns them (sphwave/boundaries/), never the kind's number."""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

FLUID = 0
FIXED = 1  # solids that stand still: the bed, the end wall, a plate on the bed
MOVING = 2  # the piston
PLATE_TOP = 3  # plate boundary particles seen only by the fluid above the plate
PLATE_BOTTOM = 4  # ... and only by the fluid below it

# a wall particle's ghost-node rule under ModifiedDBC (physics/boundary.py)
NO_GHOST = 0  # density by continuity only
GHOST_RESET = 1  # density reset to the ghost node's value
GHOST_RAISE = 2  # raised to the ghost's value, never lowered (the bed at the piston's foot)


@dataclass
class Particles:
    """All particles; boundary particles carry density (dynamic boundaries) but keep their
    prescribed position and velocity. `pid` is the particle's id, stable under re-sorting."""

    pos: np.ndarray  # (n, 2) x, z
    vel: np.ndarray  # (n, 2)
    rho: np.ndarray
    mass: np.ndarray
    kind: np.ndarray  # int8, see the constants above
    pos0: np.ndarray  # (n, 2) initial position (moving boundaries move relative to it)
    pid: np.ndarray
    mirror: np.ndarray  # (n, 2) a wall particle's offset to its ghost node (physics/boundary.py)
    ghost: np.ndarray  # int8, the ghost-node rule: NO_GHOST, GHOST_RESET or GHOST_RAISE

    @property
    def n(self) -> int:
        return self.rho.shape[0]

    @property
    def fluid(self) -> np.ndarray:
        return self.kind == FLUID

    def reorder(self, order: np.ndarray) -> None:
        """Permute every array by `order` (cell sort)."""
        for f in fields(self):
            setattr(self, f.name, np.ascontiguousarray(getattr(self, f.name)[order]))

    def copy(self) -> Particles:
        return Particles(**{f.name: getattr(self, f.name).copy() for f in fields(self)})

    @staticmethod
    def concatenate(parts: list[Particles]) -> Particles:
        out = Particles(**{f.name: np.concatenate([getattr(p, f.name) for p in parts])
                           for f in fields(Particles)})
        out.pid = np.arange(out.n, dtype=np.int64)
        return out



def kind_mask(*kinds: int) -> int:
    """The bit mask of these particle kinds (bit k for kind k)."""
    mask = 0
    for k in kinds:
        mask |= 1 << k
    return mask
