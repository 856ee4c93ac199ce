"""`SlopingBed`: a bed made of straight segments (a beach), in place of the flat bed.

The profile's vertices (x_k, z_k) run from the piston (x = 0, z = 0) to the end wall
(x = L), x increasing. Its particles are the lattice points (the fluid's lattice, extended
below the bed and under the end wall) that lie below the profile by less than ceil(2h/dp)
spacings, measured vertically: on a 1:20 slope a staircase of wall particles, as a
lattice-based pre-processor (DualSPHysics' GenCase) makes it. The fluid takes the lattice
points above the profile. With ModifiedDBC each wall particle's ghost node is its mirror
image through the profile itself (geometry.py), so the walls' densities see the true slope
(English et al. 2021, who use such ghost nodes for exactly this); with the seed's dynamic
boundary the fluid sees the staircase.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sphwave.boundaries.polyline import nearest_points
from sphwave.boundaries.walls import Wall
from sphwave.particles import FIXED, Particles


@dataclass(frozen=True)
class SlopingBed(Wall):
    """A bed through the vertices `profile` ((k, 2): x increasing from 0 to L, z >= 0)."""

    profile: np.ndarray

    @property
    def length(self) -> float:
        return float(self.profile[-1, 0])

    def height(self, x: np.ndarray) -> np.ndarray:
        """The bed's height at x (the last vertex's beyond it)."""
        return np.interp(np.asarray(x, dtype=np.float64), self.profile[:, 0], self.profile[:, 1])

    def surface(self) -> list[tuple[float, float]]:
        return [(float(x), float(z)) for x, z in self.profile]

    def particles(self, lattice) -> list[Particles]:
        dp, depth = lattice.dp, lattice.layers * lattice.dp
        xs = np.concatenate([lattice.cols, self.length + lattice.outward])
        top = float(self.profile[:, 1].max())
        zs = np.concatenate([-lattice.outward[::-1], dp * (0.5 + np.arange(int(top / dp) + 1))])
        x, z = np.meshgrid(xs, zs, indexing="ij")
        x, z = x.ravel(), z.ravel()
        below = self.height(x) - z
        # under the end wall only below z = 0: the end wall's own particles fill the rest
        keep = (below > 0.0) & (below < depth) & ((x < self.length) | (z < 0.0))
        return [lattice.points(x[keep], z[keep], FIXED)]

    def takes(self, pos: np.ndarray) -> np.ndarray:
        return pos[:, 1] < self.height(pos[:, 0])

    def penetration(self, pos: np.ndarray, piston_x: float = 0.0) -> np.ndarray:
        """The distance to the profile of the points below it; 0 above it."""
        depth = np.zeros(len(pos))
        under = self.takes(pos)
        if under.any():
            near = nearest_points(pos[under], self.profile)
            depth[under] = np.hypot(*(near - pos[under]).T)
        return depth

    def shoreline(self, pos: np.ndarray, dp: float) -> tuple[float, float]:
        """(x, z) of the water's edge on the bed: the bed under the fluid particle furthest
        up the slope among those within 1.5 dp of the bed (the wetted film; the first fluid
        layer sits dp/2 to dp above the surface). `pos` holds the fluid particles."""
        wet = pos[:, 1] - self.height(pos[:, 0]) < 1.5 * dp
        if not wet.any():
            return float("nan"), float("nan")
        x = float(pos[wet, 0].max())
        return x, float(self.height(np.array([x]))[0])

