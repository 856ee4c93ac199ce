"""The flume: its particle lattice and the solids it is assembled from (sphwave/boundaries/).

Fluid particles sit on a lattice of spacing dp at (dp/2 + i dp, dp/2 + j dp), so the fluid
fills [0, L] x [0, h] exactly, less the lattice points a solid takes (a plate's rows, the
ground under a sloping bed). Each solid is nl = ceil(2h/dp) layers of boundary particles
(enough to fill the kernel support) on the same lattice, its first layer dp from the nearest
fluid particle. Density starts hydrostatic, rho = rho0 (1 + rho0 g (h - z) / B)^(1/gamma), and
each particle's mass is rho dp^2, so that its volume m / rho is exactly the lattice cell dp^2
(with a uniform mass rho0 dp^2 the deep particles would start with too small a volume, out of
equilibrium).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sphwave.boundaries import EndWall, FlatBed, Piston, Plate, SlopingBed
from sphwave.particles import FLUID, GHOST_RAISE, GHOST_RESET, NO_GHOST, Particles
from sphwave.physics.eos import TaitEOS
from sphwave.polyline import nearest_points
from sphwave.runup import Face
from sphwave.scene import SceneError


@dataclass(frozen=True)
class Lattice:
    """The flume's lattice: fluid columns and rows, the walls' rows, the solids' layers."""

    length: float
    height: float
    depth: float
    dp: float
    layers: int
    eos: TaitEOS
    gravity: float
    behind: int = 0  # bed columns behind x = 0, where a piston that moves back travels

    @property
    def cols(self) -> np.ndarray:
        return self.dp * (0.5 + np.arange(round(self.length / self.dp)))

    @property
    def bed_cols(self) -> np.ndarray:
        """The fluid's columns and, behind x = 0, `behind` more under a retreating piston."""
        return np.concatenate([-self.dp * (0.5 + np.arange(self.behind))[::-1], self.cols])

    @property
    def rows(self) -> np.ndarray:
        return self.dp * (0.5 + np.arange(round(self.depth / self.dp)))

    @property
    def walls_z(self) -> np.ndarray:
        return self.dp * (0.5 + np.arange(round(self.height / self.dp)))

    @property
    def outward(self) -> np.ndarray:
        """Offsets of a solid's layers from its surface: dp/2 + j dp, j < layers."""
        return self.dp * (0.5 + np.arange(self.layers))

    def solid(self, xs: np.ndarray, zs: np.ndarray, kind: int, clip: bool = True) -> Particles:
        """`points` on the grid xs x zs."""
        x, z = np.meshgrid(xs, zs, indexing="ij")
        return self.points(x.ravel(), z.ravel(), kind, clip)

    def _suction_message(self, p_min: float) -> str:
        """Why the Tait EOS has no density for a solid particle's hydrostatic suction."""
        e = self.eos
        return (f"fluid.gamma = {e.gamma:g}: the Tait EOS's B = c0^2 rho0 / gamma = {e.b:.3g} "
                f"Pa (c0 = {e.c0:.3g} m/s) is below the {-p_min:.3g} Pa of suction the plate's "
                f"rows {-p_min / (e.rho0 * self.gravity):.3g} m above the water extrapolate, "
                "and p = -B is zero density; allowed: fluid.gamma below "
                f"{e.c0 * e.c0 * e.rho0 / -p_min:.3g}, or a larger fluid.coefsound")

    def points(self, x: np.ndarray, z: np.ndarray, kind: int, clip: bool = True) -> Particles:
        """Particles at rest at (x, z) with hydrostatic density (held at rho0 above the
        water unless clip is False) and volume dp^2."""
        head = np.clip(self.depth - z, 0.0, None) if clip else self.depth - z
        pressure = self.eos.rho0 * self.gravity * head
        if len(pressure) and pressure.min() <= -self.eos.b:
            raise SceneError(self._suction_message(float(pressure.min())))
        rho = self.eos.density_at_pressure(pressure)
        pos = np.column_stack([x, z]).astype(np.float64)
        n = len(pos)
        # V = m / rho = dp^2: the lattice starts in equilibrium
        return Particles(pos=pos, vel=np.zeros_like(pos), rho=rho, mass=rho * self.dp * self.dp,
                         kind=np.full(n, kind, dtype=np.int8), pos0=pos.copy(),
                         pid=np.arange(n, dtype=np.int64), mirror=np.zeros_like(pos),
                         ghost=np.full(n, NO_GHOST, dtype=np.int8))


@dataclass(frozen=True)
class Flume:
    """The solids of a flume; used by the solver, the probes and the checks for escaped
    particles."""

    length: float
    height: float
    depth: float
    dp: float
    layers: int
    bed: FlatBed | SlopingBed
    piston: Piston
    end_wall: EndWall
    plate: Plate | None = None
    behind: int = 0  # bed columns behind x = 0 (Lattice.behind)

    @property
    def boundaries(self) -> tuple:
        solids = (self.bed, self.piston, self.end_wall)
        return solids if self.plate is None else (*solids, self.plate)

    def wet_outline(self) -> np.ndarray:
        """Vertices of the polyline that bounds the fluid at t = 0: piston face, bed (over
        the step when the plate rests on it), end wall."""
        bed = self.bed.surface()
        if self.plate is not None and self.plate.on_bed:
            bed = self.plate.step(bed)
        # behind a piston that moves back the bed runs on; the piston itself takes no ghosts
        behind = -self.dp * self.behind
        start = [(0.0, self.height)] if behind == 0.0 else [(behind, self.height),
                                                             (behind, 0.0)]
        return np.array([*start, *bed, (self.length, self.height)])

    def runup_faces(self, piston_x: float = 0.0) -> list[Face]:
        """The solids' faces that water can run up (runup.py), in the order of `boundaries`:
        a sloping bed, the piston's face at x = piston_x, the end wall, a plate's ends and
        top (a flat bed has none)."""
        return [f for b in self.boundaries for f in b.runup_faces(piston_x, self.height)]

    def floor(self, x: float) -> float:
        """The height of the solid under x where a free-surface search stops: the bed, or
        the top face of a plate."""
        if self.plate is not None:
            x0, x1, z = self.plate.top_face()
            if x0 <= x <= x1:
                return z
        return float(self.bed.height(np.array([x]))[0])

    # a fluid centre this far behind a solid's surface has escaped (Flume.escaped): three
    # quarters of its lattice cell inside the solid, half-way to the first layer's centres.
    # Healthy runs keep every centre in front of the surfaces (issue 22: 0.17 dp or more at
    # 10 ppd), so the margin is for motion within a step, not for a slow leak
    ESCAPE_DEPTH = 0.25  # in spacings

    def penetrations(self, pos: np.ndarray, piston_x: float = 0.0) -> np.ndarray:
        """(solids, points): how far each point lies behind each solid's surface (m; 0 in
        front), solids in the order of `boundaries`."""
        return np.array([b.penetration(pos, piston_x) for b in self.boundaries])

    def penetration(self, pos: np.ndarray, piston_x: float = 0.0) -> np.ndarray:
        """How far each point lies behind the solids' surfaces (m; 0 in the fluid's space),
        the deepest over all solids (each solid's `penetration`)."""
        return self.penetrations(pos, piston_x).max(axis=0)

    def escaped(self, pos: np.ndarray, piston_x: float = 0.0) -> np.ndarray:
        """Mask of points more than ESCAPE_DEPTH spacings behind a solid's surface (the bed,
        the piston's face, the end wall, a plate's faces), or not finite."""
        return self.penetration_and_escaped(pos, piston_x)[1]

    def penetration_and_escaped(self, pos: np.ndarray, piston_x: float = 0.0
                                ) -> tuple[np.ndarray, np.ndarray]:
        """`penetration` (nan for a point that is not finite) and the `escaped` mask, from
        one pass over the solids."""
        finite = np.isfinite(pos[:, 0]) & np.isfinite(pos[:, 1])
        if finite.all():  # the usual case, without the copies (the watchdog's every 10 steps)
            depth = self.penetration(pos, piston_x)
            return depth, depth > self.ESCAPE_DEPTH * self.dp
        depth = np.full(len(pos), np.nan)
        depth[finite] = self.penetration(pos[finite], piston_x)
        deep = np.zeros(len(pos), dtype=bool)
        deep[finite] = depth[finite] > self.ESCAPE_DEPTH * self.dp
        return depth, deep | ~finite

    def drawn(self, pos: np.ndarray, kind: np.ndarray) -> np.ndarray:
        """Which particles an image shows (fluid and solids, without the thin plate's ghost
        rows)."""
        keep = np.ones(len(pos), dtype=bool)
        for b in self.boundaries:
            own = np.isin(kind, b.kinds)
            keep[own] &= b.drawn(pos[own], kind[own])
        return keep


def build_flume(length: float, height: float, depth: float, dp: float, coefh: float,
                eos: TaitEOS, gravity: float,
                plate: tuple[float, float, float, float] | None = None,
                column: float | None = None, profile: np.ndarray | None = None,
                motion=None) -> tuple[Particles, Flume]:
    """Particles for a flume of the given size; `plate` is (start, length, z_bottom, z_top);
    `column` (a width) keeps only the fluid with x < column (a dam-break column); `profile`
    the vertices of a sloping bed (None: flat); `motion` the piston's (wavemaker.py)."""
    layers = math.ceil(2.0 * coefh - 1e-9)
    length = round(length / dp) * dp
    # under a piston that moves back, the bed reaches a kernel support behind its furthest
    back = 0.0 if motion is None else motion.back
    behind = math.ceil(back / dp - 1e-9) + layers if back > 0.0 else 0
    lattice = Lattice(length, height, depth, dp, layers, eos, gravity, behind)
    bed = FlatBed(length) if profile is None else SlopingBed(np.asarray(profile, float), dp)
    thin = None if plate is None else Plate.on_lattice(*plate, lattice)
    flume = Flume(length, height, depth, dp, layers, bed, Piston(motion), EndWall(length), thin,
                  behind)
    cols = lattice.cols
    fluid = lattice.solid(cols if column is None else cols[cols < column], lattice.rows, FLUID)
    taken = np.logical_or.reduce([b.takes(fluid.pos) for b in flume.boundaries])
    if taken.any():
        fluid.reorder(np.flatnonzero(~taken))
    parts = [p for b in flume.boundaries for p in b.particles(lattice)]
    particles = Particles.concatenate([fluid, *parts])
    ghosted = [k for b in flume.boundaries if b.ghosted for k in b.kinds]
    walls = np.isin(particles.kind, ghosted)
    particles.mirror[walls] = mirror_offsets(particles.pos[walls], flume.wet_outline())
    particles.ghost[walls] = GHOST_RESET
    piston = flume.piston
    particles.ghost[piston.own_particles(particles)] = NO_GHOST
    particles.ghost[piston.foot(particles, coefh * dp)] = GHOST_RAISE
    return particles, flume


def mirror_offsets(pos: np.ndarray, outline: np.ndarray) -> np.ndarray:
    """Offset from each point to its mirror image through the nearest point of `outline`
    (a polyline): across a face along its normal, through the corner point in a corner."""
    return 2.0 * (nearest_points(pos, outline) - pos)
