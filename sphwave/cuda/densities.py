"""The periodic density passes on an NVIDIA GPU (numba-cuda): the MLS or Shepard filter and
the walls' densities from their ghost nodes (every reset, and the open value of the walls
near the free surface every step), one thread per particle, each running the function the
CPU loop runs for that particle (physics/filters.py, physics/boundary.py)."""

from __future__ import annotations

from numba import cuda

from sphwave.cuda.rates import THREADS, blocks, on_device
from sphwave.kernels import Kernel
from sphwave.neighbors import CellGrid, Neighbours
from sphwave.physics import boundary, filters
from sphwave.physics.boundary import ModifiedDBC

filtered_one = on_device(filters.filtered_one)
wall_one = on_device(boundary.wall_one)
surface_one = on_device(boundary.surface_one)


@cuda.jit
def _filter(pos, rho, mass, kind, cell, cell_start, nx, nz, kern, mls, plate, out):
    a = cuda.grid(1)
    if a < pos.shape[0]:
        out[a] = filtered_one(a, pos, rho, mass, kind, cell, cell_start, nx, nz, kern, mls,
                              plate)


@cuda.jit
def _walls(pos, mirror, ghost, rho, mass, kind, cell_start, grid, kern, plate, ghosted, mdbc,
           out, near):
    a = cuda.grid(1)
    if a < pos.shape[0]:
        wall_one(a, pos, mirror, ghost, rho, mass, kind, cell_start, grid, kern, plate, ghosted,
                 mdbc, out, near)


@cuda.jit
def _surface(walls, pos, mirror, rho, mass, kind, cell_start, grid, kern, plate, mdbc, out):
    j = cuda.grid(1)
    if j < walls.shape[0]:
        surface_one(walls[j], pos, mirror, rho, mass, kind, cell_start, grid, kern, plate, mdbc,
                    out)


def filter_density(pos, rho, mass, kind, nbrs: Neighbours, kern: Kernel, mls: bool, plate,
                   out) -> None:
    """physics.filters.filter_density on device arrays (nbrs' arrays on the device too)."""
    _filter[blocks(pos.shape[0]), THREADS](pos, rho, mass, kind, nbrs.cell, nbrs.cell_start,
                                           nbrs.nx, nbrs.nz, kern, mls, plate, out)


def wall_density(pos, mirror, ghost, rho, mass, kind, cell_start, grid: CellGrid, kern: Kernel,
                 plate, ghosted: int, mdbc: ModifiedDBC, out, near) -> None:
    """physics.boundary.wall_density on device arrays."""
    _walls[blocks(pos.shape[0]), THREADS](pos, mirror, ghost, rho, mass, kind, cell_start, grid,
                                          kern, plate, ghosted, mdbc, out, near)


def surface_density(walls, pos, mirror, rho, mass, kind, cell_start, grid: CellGrid,
                    kern: Kernel, plate, mdbc: ModifiedDBC, out) -> None:
    """physics.boundary.surface_density on device arrays (`walls`: indices on the device)."""
    if walls.shape[0]:
        _surface[blocks(walls.shape[0]), THREADS](walls, pos, mirror, rho, mass, kind,
                                                  cell_start, grid, kern, plate, mdbc, out)
