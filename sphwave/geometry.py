"""Particle generation for the flume: fluid, bed, piston, end wall and the optional plate.

Fluid particles sit on a lattice of spacing dp at (dp/2 + i dp, dp/2 + j dp), so the fluid
fills [0, L] x [0, h] exactly. Each solid is nl = ceil(2h/dp) layers of boundary particles
(enough to fill the kernel support), its first layer dp from the nearest fluid particle:
bed at z = -dp/2 - j dp, piston at x = -dp/2 - j dp, end wall at x = L + dp/2 + j dp.
Density starts hydrostatic, rho = rho0 (1 + rho0 g (h - z) / B)^(1/gamma).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sphwave.particles import FIXED, FLUID, MOVING, PLATE_BOTTOM, PLATE_TOP, Particles, block
from sphwave.physics.eos import TaitEOS
from sphwave.physics.plate import ThinPlate


@dataclass(frozen=True)
class Flume:
    """Where the solids are; used by probes and by the checks for escaped particles."""

    length: float
    height: float
    depth: float
    dp: float
    layers: int
    plate: ThinPlate | None = None  # the thin-plate visibility, None when there is none
    plate_box: tuple[float, float, float, float] | None = None  # x0, x1, z_bottom, z_top

    def outside(self, pos: np.ndarray, piston_x: float = 0.0) -> np.ndarray:
        """Mask of points beyond the first layer of a wall: out of the tank."""
        half = 0.5 * self.dp
        return ((pos[:, 0] < piston_x - half) | (pos[:, 0] > self.length + half)
                | (pos[:, 1] < -half) | ~np.isfinite(pos).all(axis=1))


def _hydrostatic(eos: TaitEOS, gravity: float, depth: float, z: np.ndarray) -> np.ndarray:
    return eos.density_at_pressure(eos.rho0 * gravity * np.clip(depth - z, 0.0, None))


def build_flume(length: float, height: float, depth: float, dp: float, coefh: float,
                eos: TaitEOS, gravity: float,
                plate: tuple[float, float, float, float] | None = None,
                ) -> tuple[Particles, Flume]:
    """Particles for a flume of the given size; `plate` is (start, length, z_bottom, z_top)."""
    layers = math.ceil(2.0 * coefh - 1e-9)
    ncol = round(length / dp)
    length = ncol * dp
    nrow = round(depth / dp)
    cols = dp * (0.5 + np.arange(ncol))
    rows = dp * (0.5 + np.arange(nrow))
    walls_z = dp * (0.5 + np.arange(round(height / dp)))
    outward = dp * (0.5 + np.arange(layers))
    m = eos.rho0 * dp * dp

    def solid(xs: np.ndarray, zs: np.ndarray, kind: int) -> Particles:
        x, z = np.meshgrid(xs, zs, indexing="ij")
        return block(xs, zs, kind, _hydrostatic(eos, gravity, depth, z.ravel()), m)

    fluid = solid(cols, rows, FLUID)
    bed_x = np.concatenate([-outward[::-1], cols, length + outward])
    parts = [solid(bed_x, -outward, FIXED), solid(-outward, walls_z, MOVING),
             solid(length + outward, walls_z, FIXED)]
    thin = box = None
    if plate is not None:
        thin, box, plate_parts = _plate(plate, cols, rows, dp, layers, solid)
        x, z = fluid.pos[:, 0], fluid.pos[:, 1]
        inside = (x >= box[0]) & (x <= box[1]) & (z >= box[2]) & (z <= box[3])
        fluid.reorder(np.flatnonzero(~inside))
        parts += plate_parts
    particles = Particles.concatenate([fluid, *parts])
    return particles, Flume(length, height, depth, dp, layers, thin, box)


def _plate(plate, cols, rows, dp, layers, solid):
    """Plate particles aligned with the fluid lattice: each face's first layer sits dp from
    the nearest fluid row, so the effective faces are within dp/2 of the nominal ones."""
    start, length, zb, zt = plate
    xs = cols[(cols >= start) & (cols <= start + length)]
    if xs.size == 0:
        raise ValueError(f"plate: length {length} is shorter than one particle spacing {dp}")
    box = (float(xs[0]), float(xs[-1]), zb, zt)
    above = rows[rows > zt]
    top_first = (above[0] if above.size else zt + 0.5 * dp) - dp
    tops = top_first - dp * np.arange(layers)
    if zb <= 0.0:  # resting on the bed: a solid step, no fluid below it, no thin-plate test
        zs = np.arange(top_first, -0.5 * dp, -dp)
        return None, box, [solid(xs, zs, FIXED)]
    below = rows[rows < zb]
    bottom_first = (below[-1] if below.size else zb - 0.5 * dp) + dp
    bottoms = bottom_first + dp * np.arange(layers)
    thin = ThinPlate(box[0] - 0.5 * dp, box[1] + 0.5 * dp, 0.5 * (top_first + bottom_first))
    return thin, box, [solid(xs, tops, PLATE_TOP), solid(xs, bottoms, PLATE_BOTTOM)]
