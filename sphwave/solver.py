"""The WCSPH solver: effects chosen by the scene, the neighbour list, and one symplectic step."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from sphwave.forces import compute_rates
from sphwave.geometry import Flume
from sphwave.integrate import close_density, corrector, predictor, stable_dt
from sphwave.kernels import Kernel
from sphwave.neighbors import CellGrid, cell_of_particles, counting_sort, make_grid
from sphwave.particles import FIXED, MOVING, Particles
from sphwave.physics.boundary import ModifiedDBC, wall_density
from sphwave.physics.diffusion import MolteniColagrossi
from sphwave.physics.eos import TaitEOS, tait_pressure
from sphwave.physics.filters import MLSFilter, ShepardFilter, filter_density
from sphwave.physics.plate import ThinPlate
from sphwave.physics.repulsion import LennardJonesRepulsion
from sphwave.physics.viscosity import LaminarViscosity, MonaghanArtificialViscosity
from sphwave.physics.xsph import XSPH
from sphwave.wavemaker import GoringPiston, ImpulsivePiston


class Effects(NamedTuple):
    """The effects a scene names; None means not computed (compiled out of the loops)."""

    laminar: LaminarViscosity | None = None
    artificial: MonaghanArtificialViscosity | None = None
    diffusion: MolteniColagrossi | None = None
    xsph: XSPH | None = None
    density_filter: MLSFilter | ShepardFilter | None = None
    plate: ThinPlate | None = None
    repulsion: LennardJonesRepulsion | None = None
    walls: ModifiedDBC | None = None  # None: the seed's dynamic boundary (continuity only)


@dataclass
class Solver:
    """Holds the particles and advances them; `step(dt_max)` makes one symplectic step."""

    particles: Particles
    flume: Flume
    kernel: Kernel
    eos: TaitEOS
    gravity: float
    effects: Effects
    cfl: float
    piston: GoringPiston | ImpulsivePiston | None = None
    density_update: str = "verlet"  # or "midpoint", the seed's Eq. 12 (integrate.py)
    t: float = 0.0
    steps: int = 0
    dt: float = 0.0

    def __post_init__(self) -> None:
        p = self.particles
        reach = 2.0 * self.kernel.h
        stroke = self.piston.stroke if self.piston else 0.0
        lo = p.pos.min(axis=0) - reach
        hi = p.pos.max(axis=0) + reach
        self.grid: CellGrid = make_grid(lo[0], hi[0] + stroke, lo[1],
                                        max(hi[1], self.flume.height) + 0.5 * self.flume.height,
                                        reach)
        n = p.n
        self.press = np.empty(n)
        self.acc = np.zeros((n, 2))
        self.drho = np.zeros(n)
        self.xsph_vel = np.zeros((n, 2))
        self.visc_rate = np.zeros(n)
        self._pos_n = np.empty((n, 2))
        self._vel_n = np.empty((n, 2))
        self._rho_n = np.empty(n)
        self._moving = p.kind == MOVING
        if self.piston is not None:
            # The piston and the bed within one kernel support of its stroke keep the dynamic
            # boundary (no ghost node): with ghost resets there, fluid leaked into the bed at
            # the foot of the decelerating piston (measured, docs/method.md).
            reach = self.piston.stroke + 2.0 * self.kernel.h
            p.mirror[self._moving | ((p.kind == FIXED) & (p.pos[:, 0] < reach))] = 0.0
        self.move_boundaries(self.t)
        self.sort()
        self.rates()

    # -- pieces of a step ---------------------------------------------------------------
    def move_boundaries(self, t: float) -> None:
        """Prescribed motion of the piston particles at time t."""
        if self.piston is None:
            return
        p, m = self.particles, self._moving
        p.pos[m, 0] = p.pos0[m, 0] + self.piston.position(t)
        p.vel[m, 0] = self.piston.velocity(t)

    def piston_x(self) -> float:
        return self.piston.position(self.t) if self.piston else 0.0

    def sort(self) -> None:
        """Counting-sort the particles into cells (and reorder every array to match)."""
        cells = cell_of_particles(self.particles.pos, self.grid)
        order, self.cell_start = counting_sort(cells, self.grid.ncells)
        self.particles.reorder(order)
        self.cell = cells[order]
        self._moving = self.particles.kind == MOVING

    def rates(self) -> None:
        p, e, g = self.particles, self.effects, self.grid
        tait_pressure(self.eos, p.rho, self.press)
        compute_rates(p.pos, p.vel, p.rho, self.press, p.mass, p.kind, self.cell,
                      self.cell_start, g.nx, g.nz, self.kernel, self.gravity, e.laminar,
                      e.artificial, e.diffusion, e.xsph, e.plate, e.repulsion, self.acc, self.drho,
                      self.xsph_vel, self.visc_rate)

    def filter_density(self) -> None:
        p, g, f = self.particles, self.grid, self.effects.density_filter
        out = np.empty_like(p.rho)
        filter_density(p.pos, p.rho, p.mass, p.kind, self.cell, self.cell_start, g.nx, g.nz,
                       self.kernel, isinstance(f, MLSFilter), self.effects.plate, out)
        p.rho[:] = out

    def reset_walls(self) -> None:
        """Wall densities from their ghost nodes (physics/boundary.py)."""
        p, g = self.particles, self.grid
        wall_density(p.pos, p.mirror, p.rho, p.mass, p.kind, self.cell_start, g, self.kernel,
                     self.effects.plate, self.effects.walls)

    def stable_dt(self) -> float:
        return stable_dt(self.acc, self.visc_rate, self.particles.kind, self.kernel.h,
                         self.eos.c0, self.cfl)

    def _due(self, effect: MLSFilter | ShepardFilter | ModifiedDBC | None) -> bool:
        """Whether a periodic effect (one with `every`) acts before this step."""
        return effect is not None and self.steps > 0 and self.steps % effect.every == 0

    # -- the step -------------------------------------------------------------------------
    def step(self, dt: float | None = None) -> float:
        """One step of dt (default: the stable dt); returns it. Rates at t are up to date on
        entry (computed at the end of the previous step or in __post_init__; with the Verlet
        density update the accelerations there use the pressure at n + 1/2, and serve only
        to predict v^{n+1/2} and the time step)."""
        filter_due = self._due(self.effects.density_filter)
        walls_due = self._due(self.effects.walls)
        if filter_due:
            self.filter_density()
        if walls_due:
            self.reset_walls()
        if filter_due or walls_due:
            self.rates()
        if dt is None:
            dt = self.stable_dt()
        p = self.particles
        midpoint = self.density_update == "midpoint"
        predictor(p.pos, p.vel, p.rho, p.kind, self.acc, self.drho, self.xsph_vel, dt,
                  self.eos.rho0, self._pos_n, self._vel_n, self._rho_n)
        self.move_boundaries(self.t + 0.5 * dt)
        self.rates()
        corrector(p.pos, p.vel, p.rho, p.kind, self.acc, self.drho, self.xsph_vel, dt,
                  self.eos.rho0, self._pos_n, self._vel_n, self._rho_n, midpoint)
        self.t += dt
        self.steps += 1
        self.dt = dt
        self.move_boundaries(self.t)
        self.sort()
        self.rates()
        if not midpoint:
            close_density(p.rho, p.kind, self.drho, dt, self.eos.rho0)
            tait_pressure(self.eos, p.rho, self.press)  # outputs see the pressure at n + 1
        return dt
