"""Cell-linked list built by counting sort (Hockney & Eastwood; as in DualSPHysics).

Cells are squares of side 2h (+ the pair list's skin), numbered column by column (cell =
ix * nz + iz). After sorting, the particles of a cell are contiguous, and so are the three
cells iz-1..iz+1 of a column: a particle's neighbours are found in three index ranges, one
per column left, at and right. Column by column, because a flume is long and shallow: the
three columns' particles lie close together in memory (rows of a long flume would not: at
600 k particles the cost per particle-step rose 30 % with row-by-row numbering).
Particles outside the grid are counted into the nearest edge cell (correct, just slower).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

from sphwave.jit import parallel_loop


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
    for i in range(n):
        cells[i] = cell_index(grid, pos[i, 0], pos[i, 1])
    return cells


@njit(cache=True, inline="always")
def cell_index(grid: CellGrid, x: float, z: float) -> int:
    """The cell of point (x, z); a point outside the grid gets the nearest edge cell."""
    ix = min(max(int(np.floor((x - grid.x0) / grid.size)), 0), grid.nx - 1)
    iz = min(max(int(np.floor((z - grid.z0) / grid.size)), 0), grid.nz - 1)
    return ix * grid.nz + iz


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
def column_range(cell_start: np.ndarray, cell: int, dcol: int, nx: int,
                 nz: int) -> tuple[int, int]:
    """Index range [lo, hi) of the particles in the three cells iz-1..iz+1 of column
    (column(cell) + dcol)."""
    col = cell // nz + dcol
    if col < 0 or col >= nx:
        return 0, 0
    iz = cell - (cell // nz) * nz
    lo = col * nz + max(iz - 1, 0)
    hi = col * nz + min(iz + 1, nz - 1)
    return cell_start[lo], cell_start[hi + 1]


class PairList(NamedTuple):
    """Every particle's interaction partners (a Verlet list, Verlet 1967): those of particle a
    are nbr[start[a]:start[a + 1]], its fluid partners first, up to split[a], then its
    boundary ones (the pair loop sums the two kinds in loops of their own, forces.py).
    Built with a reach of 2h + skin, it stays complete for the 2h support while no particle
    has moved more than skin / 2 since (Solver.rates)."""

    start: np.ndarray  # (n + 1) int64
    nbr: np.ndarray  # int32
    split: np.ndarray  # (n) int64


@parallel_loop()
def build_pairs(pos: np.ndarray, fluid: np.ndarray, nbrs: Neighbours, reach: float) -> PairList:
    """The pair list of sorted particles: for a fluid particle every other particle within
    `reach`, for a boundary particle the fluid ones (boundaries take density from the fluid
    only). Two passes, count then fill, each parallel over particles."""
    n = pos.shape[0]
    reach2 = reach * reach
    count = np.zeros(n + 1, dtype=np.int64)
    nothing = np.empty(0, dtype=np.int32)
    for a in prange(n):
        count[a + 1] = _partners(a, pos, fluid, nbrs, reach2, nothing, 0, 0)
    start = np.cumsum(count)
    nbr = np.empty(start[n], dtype=np.int32)
    split = np.empty(n, dtype=np.int64)
    for a in prange(n):
        split[a] = start[a] + _partners(a, pos, fluid, nbrs, reach2, nbr, start[a],
                                        start[a + 1])
    return PairList(start, nbr, split)


@njit(cache=True, inline="always")
def _partners(a, pos, fluid, nbrs, reach2, out, at, end):
    """With out empty, the number of a's partners. Otherwise write them into out[at:end],
    the fluid ones from the front and the boundary ones from the back, and return the number
    of fluid ones."""
    write = out.shape[0] > 0
    k = 0
    kf = 0
    xa = pos[a, 0]
    za = pos[a, 1]
    for dcol in range(-1, 2):
        lo, hi = column_range(nbrs.cell_start, nbrs.cell[a], dcol, nbrs.nx, nbrs.nz)
        for b in range(lo, hi):
            dx = xa - pos[b, 0]
            dz = za - pos[b, 1]
            if dx * dx + dz * dz < reach2 and b != a and (fluid[a] or fluid[b]):
                if write and fluid[b]:
                    out[at + kf] = b
                elif write:
                    out[end - 1 - (k - kf)] = b
                kf += 1 if fluid[b] else 0
                k += 1
    return kf if write else k


@parallel_loop()
def moved_beyond(pos: np.ndarray, since: np.ndarray, distance: float) -> bool:
    """Whether any particle is further than `distance` from where it was (`since`)."""
    far = 0
    for i in prange(pos.shape[0]):
        far += moved_one(i, pos, since, distance)
    return far > 0


@njit(cache=True, inline="always")
def moved_one(i, pos, since, distance) -> int:
    """1 if particle i is further than `distance` from `since[i]`, else 0."""
    dx = pos[i, 0] - since[i, 0]
    dz = pos[i, 1] - since[i, 1]
    return 1 if dx * dx + dz * dz > distance * distance else 0
