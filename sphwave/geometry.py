"""Particle generation for the flume: fluid, bed, piston, end wall and the optional plate.

Fluid particles sit on a lattice of spacing dp at (dp/2 + i dp, dp/2 + j dp), so the fluid
fills [0, L] x [0, h] exactly. Each solid is nl = ceil(2h/dp) layers of boundary particles
(enough to fill the kernel support), its first layer dp from the nearest fluid particle:
bed at z = -dp/2 - j dp, piston at x = -dp/2 - j dp, end wall at x = L + dp/2 + j dp.
Density starts hydrostatic, rho = rho0 (1 + rho0 g (h - z) / B)^(1/gamma), and each particle's
mass is rho dp^2, so that its volume m / rho is exactly the lattice cell dp^2 (with a uniform
mass rho0 dp^2 the deep particles would start with too small a volume, out of equilibrium).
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
    plate_faces: tuple[float, float] | None = None  # effective bottom and top faces (m)

    def plate_top(self) -> tuple[float, float, float] | None:
        """(x0, x1, z) of the plate's effective top face, where a surface search stops."""
        if self.plate_box is None:
            return None
        half = 0.5 * self.dp
        return self.plate_box[0] - half, self.plate_box[1] + half, self.plate_faces[1]

    def in_plate(self, pos: np.ndarray) -> np.ndarray:
        """Mask of points past the first layer of plate particles on either face (inside the
        plate, between its columns' centres)."""
        if self.plate_box is None:
            return np.zeros(len(pos), dtype=bool)
        x0, x1, _, _ = self.plate_box
        bottom, top = self.plate_faces
        half = 0.5 * self.dp
        x, z = pos[:, 0], pos[:, 1]
        return (x >= x0) & (x <= x1) & (z > bottom + half) & (z < top - half)

    def penetration(self, pos: np.ndarray, piston_x: float = 0.0) -> np.ndarray:
        """How far each point lies behind the solids' surfaces (m; 0 in the fluid's space):
        below the bed (z = 0), behind the piston's face (x = piston_x) or the end wall's
        (x = length), or inside the plate's box (its effective faces, and its end faces
        dp/2 beyond its first and last columns), where the depth is the distance to the
        nearest face. The deepest of these for each point."""
        x, z = pos[:, 0], pos[:, 1]
        depth = np.maximum.reduce([-z, piston_x - x, x - self.length, np.zeros(len(pos))])
        if self.plate_box is not None:
            half = 0.5 * self.dp
            x0, x1, _, _ = self.plate_box
            bottom, top = self.plate_faces
            inner = np.minimum.reduce([x - (x0 - half), x1 + half - x, z - bottom, top - z])
            depth = np.maximum(depth, inner)
        return depth

    def outside(self, pos: np.ndarray, piston_x: float = 0.0) -> np.ndarray:
        """Mask of points beyond the first layer of a wall: out of the tank."""
        half = 0.5 * self.dp
        return ((pos[:, 0] < piston_x - half) | (pos[:, 0] > self.length + half)
                | (pos[:, 1] < -half) | ~np.isfinite(pos).all(axis=1))


def _hydrostatic(eos: TaitEOS, gravity: float, depth: float, z: np.ndarray,
                 clip: bool = True) -> np.ndarray:
    """Density of rho0 g (depth - z), held at rho0 above the water unless clip is False."""
    head = np.clip(depth - z, 0.0, None) if clip else depth - z
    return eos.density_at_pressure(eos.rho0 * gravity * head)


def build_flume(length: float, height: float, depth: float, dp: float, coefh: float,
                eos: TaitEOS, gravity: float,
                plate: tuple[float, float, float, float] | None = None,
                column: float | None = None) -> tuple[Particles, Flume]:
    """Particles for a flume of the given size; `plate` is (start, length, z_bottom, z_top);
    `column` (a width) keeps only the fluid with x < column (a dam-break column)."""
    layers = math.ceil(2.0 * coefh - 1e-9)
    ncol = round(length / dp)
    length = ncol * dp
    nrow = round(depth / dp)
    cols = dp * (0.5 + np.arange(ncol))
    rows = dp * (0.5 + np.arange(nrow))
    walls_z = dp * (0.5 + np.arange(round(height / dp)))
    outward = dp * (0.5 + np.arange(layers))

    def solid(xs: np.ndarray, zs: np.ndarray, kind: int) -> Particles:
        x, z = np.meshgrid(xs, zs, indexing="ij")
        # the thin plate's ghosts are extrapolated above the water (see _plate)
        rho = _hydrostatic(eos, gravity, depth, z.ravel(),
                           clip=kind not in (PLATE_TOP, PLATE_BOTTOM))
        p = block(xs, zs, kind, rho, 0.0)
        p.mass = rho * dp * dp  # V = m / rho = dp^2: the lattice starts in equilibrium
        return p

    fluid = solid(cols if column is None else cols[cols < column], rows, FLUID)
    bed_x = np.concatenate([cols, length + outward])
    # The piston reaches down through the bed's depth and fills the corner itself, so that no
    # fluid slips under it as it moves (boundary particles do not interact with each other,
    # so passing over the bed costs nothing).
    piston_z = np.concatenate([-outward[::-1], walls_z])
    parts = [solid(bed_x, -outward, FIXED), solid(-outward, piston_z, MOVING),
             solid(length + outward, walls_z, FIXED)]
    thin = box = faces = None
    if plate is not None:
        thin, box, faces, removed, plate_parts = _plate(plate, cols, rows, dp, layers, solid)
        x, z = fluid.pos[:, 0], fluid.pos[:, 1]
        inside = (x >= box[0]) & (x <= box[1]) & np.isin(z, removed)
        fluid.reorder(np.flatnonzero(~inside))
        parts += plate_parts
    particles = Particles.concatenate([fluid, *parts])
    flume = Flume(length, height, depth, dp, layers, thin, box, faces)
    walls = np.isin(particles.kind, (FIXED, MOVING))
    particles.mirror[walls] = mirror_offsets(particles.pos[walls], wet_outline(flume))
    return particles, flume


def wet_outline(flume: Flume) -> np.ndarray:
    """Vertices of the polyline that bounds the fluid at t = 0: piston face, bed (over the step
    when the plate rests on it), end wall."""
    top, length = flume.height, flume.length
    pts = [(0.0, top), (0.0, 0.0)]
    if flume.plate_box is not None and flume.plate is None:  # the step at A
        x0 = flume.plate_box[0] - 0.5 * flume.dp
        x1 = flume.plate_box[1] + 0.5 * flume.dp
        zt = flume.plate_faces[1]
        pts += [(x0, 0.0), (x0, zt), (x1, zt), (x1, 0.0)]
    pts += [(length, 0.0), (length, top)]
    return np.array(pts)


def mirror_offsets(pos: np.ndarray, outline: np.ndarray) -> np.ndarray:
    """Offset from each point to its mirror image through the nearest point of `outline`
    (a polyline): across a face along its normal, through the corner point in a corner."""
    a, b = outline[:-1], outline[1:]
    seg = b - a
    rel = pos[:, None, :] - a[None, :, :]
    t = np.clip((rel * seg).sum(-1) / (seg * seg).sum(-1), 0.0, 1.0)
    foot = a[None] + t[..., None] * seg[None]
    dist = np.linalg.norm(pos[:, None, :] - foot, axis=-1)
    nearest = foot[np.arange(len(pos)), dist.argmin(axis=1)]
    return 2.0 * (nearest - pos)


def _plate(plate, cols, rows, dp, layers, solid):
    """Plate particles aligned with the fluid lattice. The fluid rows within the plate (at
    least the one nearest its middle) are removed; each face's first layer of boundary
    particles sits dp from the nearest remaining fluid row, so the effective faces lie
    within dp/2 of the nominal ones. Returns the thin-plate test (None for a plate on the
    bed), the nominal box, the effective faces, the removed rows and the particles.

    Each side's set (see physics/plate.py) holds the plate's own rows and `layers - 1`
    rows of ghosts beyond the other face, which stand in for the fluid the plate hides from
    the fluid over (or under) it. They start at the hydrostatic pressure of the fluid they
    stand beside, extrapolated (negative) above the still water, and are not clamped at rho0
    (integrate.py): at a plate in the surface (D), ghosts held at p = 0 above the water push
    the fluid under the plate down and drive a circulation under its ends (8 % of sqrt(g h)
    within 1 s of still water, measured)."""
    start, length, zb, zt = plate
    eps = 1e-9 * dp
    xs = cols[(cols >= start - eps) & (cols <= start + length + eps)]
    if xs.size == 0:
        raise ValueError(f"plate: length {length} is shorter than one particle spacing {dp}")
    box = (float(xs[0]), float(xs[-1]), zb, zt)
    removed = rows[(rows >= zb - eps) & (rows <= zt + eps)]
    if removed.size == 0:
        removed = rows[[np.argmin(np.abs(rows - 0.5 * (zb + zt)))]]
    above = rows[rows > removed[-1]]
    top_first = (above[0] if above.size else removed[-1] + dp) - dp
    if zb <= eps:  # resting on the bed: a solid step, no fluid below it, no thin-plate test
        zs = np.arange(top_first, -0.5 * dp, -dp)
        return None, box, (0.0, top_first + 0.5 * dp), removed, [solid(xs, zs, FIXED)]
    below = rows[rows < removed[0]]
    bottom_first = (below[-1] if below.size else 0.0) + dp
    own = round((top_first - bottom_first) / dp) + 1
    ghosts = dp * np.arange(1, layers)
    own_rows = bottom_first + dp * np.arange(own)
    eps = 1e-6 * dp
    thin = ThinPlate(box[0] - 0.5 * dp, box[1] + 0.5 * dp, 0.5 * (top_first + bottom_first),
                     bottom_first - eps, top_first + eps)
    faces = (bottom_first - 0.5 * dp, top_first + 0.5 * dp)
    parts = [solid(xs, own_rows, PLATE_TOP), solid(xs, bottom_first - ghosts, PLATE_TOP),
             solid(xs, own_rows, PLATE_BOTTOM), solid(xs, top_first + ghosts, PLATE_BOTTOM)]
    return thin, box, faces, removed, parts
