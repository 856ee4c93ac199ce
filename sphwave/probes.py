"""Probes: pure functions of one state (particles sorted into cells, the kernel, the solids)
that the run's callbacks and the post-processing of VTU files share (DESIGN.md, "Probes").

- Free surface at x: the highest z where the kernel sum sum_b V_b W(r - r_b) over the fluid
  equals 1/2 (a half-filled kernel); eta = z - h.
- Free surface by volume at x: the water column's height from the fluid's volume over x,
  D = sum_b V_b phi(x_b - x) / Phi with a Gaussian phi of width dp and Phi its share inside the
  fluid's reach (piston face to end wall), plus the solids the column stands on or holds
  (the bed's mean height, a plate's thickness); eta = z_bed + D - h. No surface threshold:
  mass conservation alone, which a crest over a stretched column does not bias.
- Pressure (or any field) at a point: first-order MLS interpolation (the correction of
  physics/filters.py, with Shepard sum f V W / sum V W as its fallback). Shepard alone is
  biased next to a wall, where the kernel is cut: in hydrostatic water it reads rho g times
  the offset of the kernel's centroid too low (7.7 % at a plate face at h = 1.3 dp); the
  first-order correction reproduces any linear field, so the hydrostatic one exactly.
- Pressure sensors: the pressure interpolated on a solid's face, averaged over the sensor's
  size (sensors.py).
- Face forces: the pressure interpolated along a solid's face and summed by the midpoint
  rule (the plate's vertical force, the piston's horizontal force).
- Energies: the fluid's kinetic and potential energy.
Fluid behind a thin plate is invisible to a probe point (the solver's own visibility test).
A `Cloud` is the state as the probes read it; in a run it is built on the solver's own cell
list (`Cloud.of_solver`), from a file by sorting the snapshot into the run's grid
(`Cloud.of_arrays`): the same arrays in the same order give the same numbers.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit
from scipy.special import erf

from sphwave.kernels import Kernel, kernel_w
from sphwave.neighbors import (
    CellGrid,
    cell_index,
    cell_of_particles,
    column_range,
    counting_sort,
    make_grid,
)
from sphwave.particles import FLUID
from sphwave.physics.mls import NO_MOMENTS, add_moments, mls_value, singular, value_weights
from sphwave.physics.plate import ThinPlate, visible


class Cloud(NamedTuple):
    """Particles sorted into the cells of `grid` (cell_start: ncells + 1) with their volume
    m / rho; `order` maps the sorted index to the caller's index (None: the same)."""

    pos: np.ndarray
    vol: np.ndarray
    kind: np.ndarray
    cell_start: np.ndarray
    grid: CellGrid
    order: np.ndarray | None

    @classmethod
    def of_arrays(cls, pos, rho, mass, kind, grid: CellGrid) -> Cloud:
        cells = cell_of_particles(pos, grid)
        order, start = counting_sort(cells, grid.ncells)
        return cls(np.ascontiguousarray(pos[order]), np.ascontiguousarray(mass[order] / rho[order]),
                   np.ascontiguousarray(kind[order]), start, grid, order)

    @classmethod
    def around(cls, pos, rho, mass, kind, h: float) -> Cloud:
        """`of_arrays` on a grid of 2h cells that covers the particles (arrays not from a
        run)."""
        reach = 2.0 * h
        lo, hi = pos.min(axis=0) - reach, pos.max(axis=0) + reach
        return cls.of_arrays(pos, rho, mass, kind, make_grid(lo[0], hi[0], lo[1], hi[1], reach))

    @classmethod
    def of_solver(cls, solver) -> Cloud:
        """The solver's particles, already sorted by its last `sort` (no copies)."""
        p = solver.particles
        return cls(p.pos, p.mass / p.rho, p.kind, solver.cell_start, solver.grid, None)

    def sorted(self, values: np.ndarray) -> np.ndarray:
        """A per-particle field (in the caller's order) in the cloud's order."""
        ordered = values if self.order is None else values[self.order]
        return np.ascontiguousarray(ordered, dtype=np.float64)


@njit(cache=True)
def _kernel_sum(px, pz, pos, vol, kind, start, grid: CellGrid, kern: Kernel, plate):
    """The fluid's share of the support at (px, pz) that the solids leave free:
    sum_fluid V W / (1 - sum_solid V W), over the particles the point sees. Where no solid is
    within 2h this is the plain kernel sum; by a wall it counts the kernel the wall cuts off,
    so that the surface (the share 1/2) reads the water's level up to the wall."""
    supp2 = 4.0 * kern.h * kern.h
    cell = cell_index(grid, px, pz)
    fluid = 0.0
    solid = 0.0
    for dcol in range(-1, 2):
        lo, hi = column_range(start, cell, dcol, grid.nx, grid.nz)
        for b in range(lo, hi):
            dx = px - pos[b, 0]
            dz = pz - pos[b, 1]
            r2 = dx * dx + dz * dz
            if r2 >= supp2 or not visible(plate, px, pz, pos[b, 0], pos[b, 1], kind[b]):
                continue
            vw = vol[b] * kernel_w(kern, np.sqrt(r2))
            if kind[b] == FLUID:
                fluid += vw
            else:
                solid += vw
    return fluid / max(1.0 - solid, 0.05)  # (inside a solid the share is not defined)


# The largest noise gain a pressure sensor's first-order MLS reading may have: its Lebesgue
# constant sum_b |psi_b| (psi_b the MLS weights, summing to 1) is 1 inside the fluid and 1.69
# on a filled lattice at a wall or in a corner (a half or a quarter support); a thin or ragged
# support (an impact's front: 10-3,000 measured, docs/notebook.md 2026-12-18) amplifies the
# particles' pressure noise that many times, and the sensor falls back to Shepard's reading.
# The face integrals (piston, plate) keep the fit: there the fallback's Shepard values at the
# free surface raised the piston's work on the solitary wave by 4 %, from 1.4 % under the
# long-wave estimate to 2.6 % over it (tests/test_wave_regression.py).
LEBESGUE_MAX = 3.0


@njit(cache=True)
def _fields(px, pz, pos, vol, kind, start, grid: CellGrid, values, kern: Kernel, plate,
            gain_max, out):
    """First-order MLS interpolation of `values` at each point (NaN with no fluid near),
    Shepard's where A is singular or the MLS weights' Lebesgue constant exceeds `gain_max`."""
    for i in range(px.shape[0]):
        out[i] = _field_at(px[i], pz[i], pos, vol, kind, start, grid, values, kern, plate,
                           gain_max)


@njit(cache=True)
def _field_at(x, z, pos, vol, kind, start, grid: CellGrid, values, kern: Kernel, plate,
              gain_max):
    """`_fields` at one point: a first sweep over the fluid it sees sums the MLS moments,
    a second (with a finite `gain_max`) the MLS weights psi_b, their Lebesgue constant
    sum |psi_b| and the value."""
    supp2 = 4.0 * kern.h * kern.h
    cell = cell_index(grid, x, z)
    m = NO_MOMENTS
    det = c0 = c1 = c2 = 0.0
    gain = value = shepard = 0.0
    for sweep in range(2):
        for dcol in range(-1, 2):
            lo, hi = column_range(start, cell, dcol, grid.nx, grid.nz)
            for b in range(lo, hi):
                if kind[b] != FLUID:
                    continue
                dx = x - pos[b, 0]
                dz = z - pos[b, 1]
                r2 = dx * dx + dz * dz
                if r2 >= supp2 or not visible(plate, x, z, pos[b, 0], pos[b, 1], FLUID):
                    continue
                vw = vol[b] * kernel_w(kern, np.sqrt(r2))
                if sweep == 0:
                    m = add_moments(m, vw, vw * values[b], dx, dz)
                else:
                    psi = vw * (c0 + c1 * dx + c2 * dz) / det
                    gain += abs(psi)
                    value += psi * values[b]
        if sweep == 0:
            if m[0] <= 0.0:
                return np.nan
            if gain_max == np.inf:
                return mls_value(m)
            shepard = m[6] / m[0]
            det, c0, c1, c2 = value_weights(m)
            if singular(m, det):
                return shepard
    return value if gain <= LEBESGUE_MAX else shepard


@njit(cache=True)
def _column_top(x, pos, kind, start, grid: CellGrid, reach):
    """The highest fluid particle with x - reach <= x_b < x + reach (-inf if none)."""
    ix = min(max(int(np.floor((x - grid.x0) / grid.size)), 0), grid.nx - 1)
    top = -np.inf
    lo = start[max(ix - 1, 0) * grid.nz]  # columns ix-1..ix+1, all their cells
    hi = start[(min(ix + 1, grid.nx - 1) + 1) * grid.nz]
    for b in range(lo, hi):
        if kind[b] == FLUID and x - reach <= pos[b, 0] < x + reach and pos[b, 1] > top:
            top = pos[b, 1]
    return top


@njit(cache=True)
def _surface(x, z_floor, z_top, pos, vol, kind, start, grid, kern: Kernel, plate, tol):
    """Highest z in [z_floor, z_top] where the kernel sum crosses 1/2 (z_floor if none)."""
    step = 0.25 * kern.h
    z_hi = z_top
    z = z_top
    while z > z_floor:
        z = max(z - step, z_floor)
        if _kernel_sum(x, z, pos, vol, kind, start, grid, kern, plate) >= 0.5:
            lo = z
            hi = z_hi
            while hi - lo > tol:
                mid = 0.5 * (lo + hi)
                if _kernel_sum(x, mid, pos, vol, kind, start, grid, kern, plate) >= 0.5:
                    lo = mid
                else:
                    hi = mid
            return 0.5 * (lo + hi)
        z_hi = z
    return z_floor


def free_surface(cloud: Cloud, kern: Kernel, plate: ThinPlate | None, x: float,
                 floor: float = 0.0) -> float:
    """Height z of the free surface above x (m). The search stops at `floor` (the bed, or
    a plate's top face: Flume.floor), which a dry x gives."""
    reach = 2.0 * kern.h
    top = _column_top(float(x), cloud.pos, cloud.kind, cloud.cell_start, cloud.grid, reach)
    if not np.isfinite(top):
        return floor
    return _surface(float(x), floor, top + reach, cloud.pos, cloud.vol, cloud.kind,
                    cloud.cell_start, cloud.grid, kern, plate, 1e-4 * kern.h)


def volume_surface(cloud: Cloud, flume, x: float, piston_x: float = 0.0) -> float:
    """Height z of the free surface above x (m) from the fluid's volume over it (the module
    docstring): z = (sum_b V_b phi_b + solids) / Phi with phi(s) = exp(-s^2 / (2 dp^2)) /
    (sqrt(2 pi) dp) on the window [x - 5 dp, x + 5 dp] cut to the fluid's reach
    [piston_x, length], Phi = int phi over that window, and each particle spread over its
    lattice cell: phi_b = (1/dp) int phi over [x_b - dp/2, x_b + dp/2] within the window, so
    that a lattice's cells tile it exactly, up to a wall. The solids: a plate's thickness
    times int phi over its extent, the bed's height by the midpoint rule on 0.05 dp (exact
    for a flat bed). The Gaussian's smoothing lowers a crest of curvature -2 k^2 H by about
    (k dp)^2 of H (0.1 % for the seed's wave at 10 ppd)."""
    sigma = flume.dp
    half = 0.5 * flume.dp
    lo, hi = max(x - 5.0 * sigma, piston_x), min(x + 5.0 * sigma, flume.length)
    if hi <= lo:
        return float("nan")
    span = math.sqrt(0.5) / sigma

    def mass(a, b):  # int phi over [a, b] (offsets from x), cut to the window
        a, b = np.clip(a, lo - x, hi - x), np.clip(b, lo - x, hi - x)
        return 0.5 * (erf(b * span) - erf(a * span))

    sel = (cloud.kind == FLUID) & (np.abs(cloud.pos[:, 0] - x) < 5.0 * sigma + half)
    d = cloud.pos[sel, 0] - x
    column = float((cloud.vol[sel] * mass(d - half, d + half)).sum()) / flume.dp
    n = max(1, round((hi - lo) / (0.05 * sigma)))
    s = lo + (np.arange(n) + 0.5) * (hi - lo) / n
    weights = np.exp(-0.5 * ((s - x) / sigma) ** 2) / (sigma * math.sqrt(2.0 * math.pi))
    column += float((flume.bed.height(s) * weights).sum()) * (hi - lo) / n
    if flume.plate is not None:
        x0, x1 = flume.plate.extent()
        bottom, top = flume.plate.faces
        column += (top - max(bottom, 0.0)) * float(mass(x0 - x, x1 - x))
    return column / float(mass(lo - x, hi - x))


def field(cloud: Cloud, kern: Kernel, plate: ThinPlate | None, values: np.ndarray, x,
          z, gain_max: float = math.inf) -> np.ndarray | float:
    """Interpolated (first-order MLS) value of a per-particle field (in the caller's order)
    at the points (x, z), Shepard's where the fit's weights would amplify the particles' noise
    more than `gain_max` times (LEBESGUE_MAX); NaN where no fluid is within 2h."""
    px, pz = np.broadcast_arrays(np.asarray(x, dtype=np.float64),
                                 np.asarray(z, dtype=np.float64))
    out = np.empty(px.size)
    _fields(np.ascontiguousarray(px.ravel()), np.ascontiguousarray(pz.ravel()), cloud.pos,
            cloud.vol, cloud.kind, cloud.cell_start, cloud.grid, cloud.sorted(values), kern,
            plate, float(gain_max), out)
    return float(out[0]) if px.ndim == 0 else out.reshape(px.shape)


def plate_pressures(cloud: Cloud, kern: Kernel, plate, press: np.ndarray,
                    x_probe: float) -> tuple[float, float, float]:
    """(F_z, p_above, p_below) of a plate (boundaries/plate.py): the pressure interpolated
    on each effective face, from the fluid on that face's side, at every plate column and
    at x_probe; F_z per unit width is the midpoint-rule integral of p_below - p_above. A
    plate on the bed has no fluid below: p_below is 0 there (F_z = -int p_above)."""
    xs = np.append(plate.columns, x_probe)
    bottom, top = plate.faces
    above = np.nan_to_num(field(cloud, kern, plate.visibility, press, xs, top))
    below = np.zeros_like(above) if plate.on_bed else np.nan_to_num(
        field(cloud, kern, plate.visibility, press, xs, bottom))
    force = float(((below - above)[:-1]).sum() * plate.dp)
    return force, float(above[-1]), float(below[-1])


def sensor_pressures(cloud: Cloud, kern: Kernel, plate: ThinPlate | None, press: np.ndarray,
                     sensors) -> np.ndarray:
    """Each pressure sensor's reading (sensors.py): the mean over its face of the pressure
    interpolated there (`field`, with LEBESGUE_MAX), by the trapezoidal rule; 0 where it is
    dry (no fluid within 2h: a transducer in air reads the ambient pressure)."""
    pts = np.vstack([s.points for s in sensors])
    values = np.nan_to_num(field(cloud, kern, plate, press, pts[:, 0], pts[:, 1],
                                 LEBESGUE_MAX))
    each = np.split(values, np.cumsum([len(s.weights) for s in sensors])[:-1])
    return np.array([v @ s.weights for v, s in zip(each, sensors, strict=True)])


def piston_force(cloud: Cloud, kern: Kernel, press: np.ndarray, piston_x: float, dp: float,
                 height: float) -> float:
    """F_x per unit width on the piston: the pressure interpolated half a spacing in front
    of its face x = X(t) (its first layer sits at X - dp/2), every dp up the flume, summed
    by the midpoint rule; suction is not counted (no suction on a free surface)."""
    zs = dp * (0.5 + np.arange(round(height / dp)))
    face = piston_x + 0.5 * dp
    p = np.nan_to_num(field(cloud, kern, None, press, np.full_like(zs, face), zs))
    return float(np.clip(p, 0.0, None).sum() * dp)


def energies(pos: np.ndarray, vel: np.ndarray, mass: np.ndarray, kind: np.ndarray,
             gravity: float) -> tuple[float, float]:
    """(kinetic, potential) energy of the fluid per unit width (J/m), potential from z = 0:
    sum m |v|^2 / 2 and sum m g z over the fluid."""
    kinetic, potential = _fluid_energies(pos, vel, mass, kind, gravity)
    return float(kinetic), float(potential)


@njit(cache=True)
def _fluid_energies(pos, vel, mass, kind, gravity):
    """One pass over the particles: the energy budget samples it every few steps, and the
    NumPy form (masks, temporaries) cost 3 % of the main job's step (2026-12-20)."""
    kinetic = 0.0
    potential = 0.0
    for i in range(kind.shape[0]):
        if kind[i] == FLUID:
            kinetic += mass[i] * (vel[i, 0] * vel[i, 0] + vel[i, 1] * vel[i, 1])
            potential += mass[i] * pos[i, 1]
    return 0.5 * kinetic, gravity * potential
