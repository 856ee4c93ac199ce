"""Cell-linked list built by counting sort (Hockney & Eastwood; as in DualSPHysics).

Cells are squares of side 2h, numbered row by row (cell = iz * nx + ix). After sorting,
the particles of a cell are contiguous, and so are the three cells ix-1..ix+1 of a row:
a particle's neighbours are found in three index ranges, one per row above, at and below.
Particles outside the grid are counted into the nearest edge cell (correct, just slower).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit


class CellGrid(NamedTuple):
    x0: float
    z0: float
    size: float
    nx: int
    nz: int

    @property
    def ncells(self) -> int:
        return self.nx * self.nz


def make_grid(xmin: float, xmax: float, zmin: float, zmax: float, size: float) -> CellGrid:
    """A grid of cells of side `size` covering [xmin, xmax] x [zmin, zmax]."""
    nx = max(1, int(np.ceil((xmax - xmin) / size)))
    nz = max(1, int(np.ceil((zmax - zmin) / size)))
    return CellGrid(float(xmin), float(zmin), float(size), nx, nz)


class Neighbours(NamedTuple):
    """The cell list of sorted particles, as the pair loops read it: each particle's cell,
    the start of every cell in the sorted arrays (ncells + 1) and the grid's shape."""

    cell: np.ndarray
    cell_start: np.ndarray
    nx: int
    nz: int


@njit(cache=True)
def cell_of_particles(pos: np.ndarray, grid: CellGrid) -> np.ndarray:
    n = pos.shape[0]
    cells = np.empty(n, dtype=np.int64)
    inv = 1.0 / grid.size
    for i in range(n):
        ix = int(np.floor((pos[i, 0] - grid.x0) * inv))
        iz = int(np.floor((pos[i, 1] - grid.z0) * inv))
        ix = min(max(ix, 0), grid.nx - 1)
        iz = min(max(iz, 0), grid.nz - 1)
        cells[i] = iz * grid.nx + ix
    return cells


@njit(cache=True)
def counting_sort(cells: np.ndarray, ncells: int) -> tuple[np.ndarray, np.ndarray]:
    """Permutation that sorts particles by cell (stable), and cell_start (ncells + 1)."""
    start = np.zeros(ncells + 1, dtype=np.int64)
    for c in cells:
        start[c + 1] += 1
    for c in range(ncells):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(cells.shape[0], dtype=np.int64)
    for i in range(cells.shape[0]):
        c = cells[i]
        order[fill[c]] = i
        fill[c] += 1
    return order, start


@njit(cache=True, inline="always")
def row_range(cell_start: np.ndarray, cell: int, drow: int, nx: int, nz: int) -> tuple[int, int]:
    """Index range [lo, hi) of the particles in the three cells of row (row(cell) + drow)."""
    row = cell // nx + drow
    if row < 0 or row >= nz:
        return 0, 0
    col = cell - (cell // nx) * nx
    lo = row * nx + max(col - 1, 0)
    hi = row * nx + min(col + 1, nx - 1)
    return cell_start[lo], cell_start[hi + 1]
