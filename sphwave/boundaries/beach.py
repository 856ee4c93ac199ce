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

The surface the particles make is the staircase's, `surface_height`: half a spacing above
the highest bed particle of each lattice column, which lies from dp/2 below to dp/2 above
the profile; a fluid particle resting on a stair can be dp/2 below the profile and still be
outside the solid, and one at a riser is a stair's width from being inside. The checks for
fluid inside the solid (`penetration`, and Flume.outside through it) use the staircase; the
run-up (runup.py) is read on the profile. (Columns shifted to follow the profile, with the fluid's
lattice kept, left rows of holes over the slope and still water reached 30 % of sqrt(g d):
docs/notebook.md, 2026-12-16.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sphwave.boundaries.walls import Wall
from sphwave.particles import FIXED, Particles
from sphwave.runup import Face


@dataclass(frozen=True)
class SlopingBed(Wall):
    """A bed through the vertices `profile` ((k, 2): x increasing from 0 to L, z >= 0), on a
    lattice of spacing dp."""

    profile: np.ndarray
    dp: float
    name = "sloping bed"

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
        xs = np.concatenate([lattice.bed_cols, self.length + lattice.outward])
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

    def runup_faces(self, piston_x: float, height: float) -> list[Face]:
        """The profile itself (the run-up is read on the slope, not on the staircase)."""
        return [Face(self.name, np.asarray(self.profile, dtype=np.float64))]

    def surface_height(self, x: np.ndarray) -> np.ndarray:
        """The staircase's top over x: dp/2 above the highest bed particle of the lattice
        column x lies in (at z = dp/2 + k dp, below the profile: `particles`),
        ceil((b - dp/2) / dp) dp for the profile's height b at the column's centre."""
        dp = self.dp
        col = dp * (0.5 + np.floor(np.asarray(x, dtype=np.float64) / dp))
        return np.ceil((self.height(col) - 0.5 * dp) / dp - 1e-9) * dp

    def penetration(self, pos: np.ndarray, piston_x: float = 0.0) -> np.ndarray:
        """How far points lie inside the staircase (the union of its columns, each dp wide,
        up to its top): the shorter of the way up to the column's top and the way sideways
        to a neighbouring column whose top is below the point (a stair's riser); 0 outside."""
        dp = self.dp
        x, z = pos[:, 0], pos[:, 1]
        depth = self.surface_height(x) - z
        left = x - dp * np.floor(x / dp)  # the way to the column's left and right edges
        for side, way in ((-1.0, left), (1.0, dp - left)):
            open_side = self.surface_height(x + side * dp) <= z
            depth = np.where(open_side, np.minimum(depth, way), depth)
        return np.maximum(depth, 0.0)
