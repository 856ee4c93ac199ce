"""The submerged horizontal plate: a thin plate in the water, or a step on the bed.

Its particles are aligned with the fluid lattice. The fluid rows within the plate (at least
the one nearest its middle) are taken out; each face's first layer of boundary particles sits
dp from the nearest remaining fluid row, so the effective faces lie within dp/2 of the
nominal ones.

- In the water (`on_bed` False): the thin-plate particle sets of physics/plate.py. Each
  side's set (PLATE_TOP for the fluid above, PLATE_BOTTOM for the fluid below) holds the
  plate's own rows and `layers - 1` rows of ghosts beyond the other face, which stand in for
  the fluid the plate hides from the fluid over (or under) it. They start at the hydrostatic
  pressure of the fluid they stand beside, extrapolated (negative) above the still water, and
  are not clamped at rho0: at a plate in the surface (D), ghosts held at p = 0 above the water
  push the fluid under the plate down and drive a circulation under its ends (8 % of
  sqrt(g h) within 1 s of still water, measured). Images leave the ghost rows out.
- On the bed (`on_bed`, position A): a solid step of wall particles (clamped, ghosted), with
  no fluid below it and no visibility rule; the bed's surface steps over it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sphwave.particles import FIXED, PLATE_BOTTOM, PLATE_TOP, Particles
from sphwave.physics.plate import ThinPlate
from sphwave.runup import Face


@dataclass(frozen=True)
class Plate:
    """A plate over the lattice columns `columns`, with effective faces `faces` (bottom, top)."""

    columns: np.ndarray  # x of its particle columns (on the fluid lattice)
    nominal: tuple[float, float]  # the scene's bottom and top faces (m)
    faces: tuple[float, float]  # effective bottom and top faces (m)
    first: tuple[float, float]  # z of the first particle layer under each face (nan: none)
    removed: np.ndarray  # the fluid rows it takes
    on_bed: bool
    visibility: ThinPlate | None  # the thin-plate rule (None on the bed)
    dp: float
    layers: int
    name = "plate"

    @classmethod
    def on_lattice(cls, start: float, length: float, z_bottom: float, z_top: float,
                   lattice) -> Plate:
        dp = lattice.dp
        eps = 1e-9 * dp
        cols, rows = lattice.cols, lattice.rows
        xs = cols[(cols >= start - eps) & (cols <= start + length + eps)]
        if xs.size == 0:
            raise ValueError(f"plate: length {length} is shorter than one particle spacing {dp}")
        removed = rows[(rows >= z_bottom - eps) & (rows <= z_top + eps)]
        if removed.size == 0:
            removed = rows[[np.argmin(np.abs(rows - 0.5 * (z_bottom + z_top)))]]
        above = rows[rows > removed[-1]]
        top_first = (above[0] if above.size else removed[-1] + dp) - dp
        nominal = (z_bottom, z_top)
        if z_bottom <= eps:  # resting on the bed: a solid step
            return cls(xs, nominal, (0.0, top_first + 0.5 * dp), (np.nan, top_first), removed,
                       True, None, dp, lattice.layers)
        below = rows[rows < removed[0]]
        bottom_first = (below[-1] if below.size else 0.0) + dp
        tiny = 1e-6 * dp
        thin = ThinPlate(float(xs[0]) - 0.5 * dp, float(xs[-1]) + 0.5 * dp,
                         0.5 * (top_first + bottom_first), bottom_first - tiny, top_first + tiny)
        faces = (bottom_first - 0.5 * dp, top_first + 0.5 * dp)
        return cls(xs, nominal, faces, (bottom_first, top_first), removed, False, thin, dp,
                   lattice.layers)

    # -- the rules ------------------------------------------------------------------------
    @property
    def kinds(self) -> tuple[int, ...]:
        return (FIXED,) if self.on_bed else (PLATE_TOP, PLATE_BOTTOM)

    @property
    def clamped(self) -> bool:
        return self.on_bed

    @property
    def ghosted(self) -> bool:
        return self.on_bed

    @property
    def repulsion_key(self) -> str:
        return "wall_repulsion" if self.on_bed else "plate_repulsion"

    # -- geometry -------------------------------------------------------------------------
    @property
    def box(self) -> tuple[float, float, float, float]:
        """(x of the first column, x of the last column, nominal bottom, nominal top)."""
        return float(self.columns[0]), float(self.columns[-1]), *self.nominal

    def extent(self) -> tuple[float, float]:
        """The plate's effective end faces, dp/2 beyond its first and last columns."""
        half = 0.5 * self.dp
        return float(self.columns[0]) - half, float(self.columns[-1]) + half

    def top_face(self) -> tuple[float, float, float]:
        """(x0, x1, z) of the effective top face, where a surface search stops."""
        x0, x1 = self.extent()
        return x0, x1, self.faces[1]

    def runup_faces(self, piston_x: float, height: float) -> list[Face]:
        """Its seaward end, top face and shoreward end (runup.py)."""
        x0, x1 = self.extent()
        bottom, top = self.faces
        return [Face("plate seaward end", np.array([[x0, bottom], [x0, top]])),
                Face("plate top", np.array([[x0, top], [x1, top]])),
                Face("plate shoreward end", np.array([[x1, top], [x1, bottom]]))]

    def particles(self, lattice) -> list[Particles]:
        dp, xs = self.dp, self.columns
        bottom_first, top_first = self.first
        if self.on_bed:
            return [lattice.solid(xs, np.arange(top_first, -0.5 * dp, -dp), FIXED)]
        own = round((top_first - bottom_first) / dp) + 1
        ghosts = dp * np.arange(1, self.layers)
        own_rows = bottom_first + dp * np.arange(own)
        # the ghosts are extrapolated above the water (see the module docstring)
        return [lattice.solid(xs, own_rows, PLATE_TOP, clip=False),
                lattice.solid(xs, bottom_first - ghosts, PLATE_TOP, clip=False),
                lattice.solid(xs, own_rows, PLATE_BOTTOM, clip=False),
                lattice.solid(xs, top_first + ghosts, PLATE_BOTTOM, clip=False)]

    def takes(self, pos: np.ndarray) -> np.ndarray:
        """The fluid lattice points of the removed rows over the plate's columns."""
        x, z = pos[:, 0], pos[:, 1]
        return (x >= self.columns[0]) & (x <= self.columns[-1]) & np.isin(z, self.removed)

    def penetration(self, pos: np.ndarray, piston_x: float = 0.0) -> np.ndarray:
        """Depth inside the plate's box (its effective faces and end faces): the distance to
        the nearest face; 0 outside."""
        x0, x1 = self.extent()
        bottom, top = self.faces
        x, z = pos[:, 0], pos[:, 1]
        inner = np.minimum.reduce([x - x0, x1 - x, z - bottom, top - z])
        return np.maximum(inner, 0.0)

    def step(self, bed: list[tuple[float, float]]) -> list[tuple[float, float]]:
        """The flat bed's surface with the step over it (a plate on the bed)."""
        x0, x1 = self.extent()
        zt = self.faces[1]
        return [bed[0], (x0, 0.0), (x0, zt), (x1, zt), (x1, 0.0), *bed[1:]]

    def drawn(self, pos: np.ndarray, kind: np.ndarray) -> np.ndarray:
        """All but the ghost rows, which reach beyond the faces into the other side."""
        if self.on_bed:
            return np.ones(len(pos), dtype=bool)
        bottom, top = self.faces
        return (pos[:, 1] >= bottom) & (pos[:, 1] <= top)
