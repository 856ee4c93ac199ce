"""Particle kinds and the particle arrays (structure of arrays)."""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

FLUID = 0
FIXED = 1  # bed and walls
MOVING = 2  # piston
PLATE_TOP = 3  # plate boundary particles seen only by the fluid above the plate
PLATE_BOTTOM = 4  # ... and only by the fluid below it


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


def block(xs: np.ndarray, zs: np.ndarray, kind: int, rho: float | np.ndarray,
          mass: float) -> Particles:
    """Particles on the lattice xs x zs (meshgrid), at rest."""
    x, z = np.meshgrid(xs, zs, indexing="ij")
    pos = np.column_stack([x.ravel(), z.ravel()]).astype(np.float64)
    n = pos.shape[0]
    rho_arr = np.broadcast_to(np.asarray(rho, dtype=np.float64), (n,)).copy() \
        if np.ndim(rho) == 0 else np.asarray(rho, dtype=np.float64)
    return Particles(pos=pos, vel=np.zeros_like(pos), rho=rho_arr, mass=np.full(n, mass),
                     kind=np.full(n, kind, dtype=np.int8), pos0=pos.copy(),
                     pid=np.arange(n, dtype=np.int64), mirror=np.zeros_like(pos))
