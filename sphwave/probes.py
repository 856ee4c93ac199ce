"""Probes by SPH-kernel interpolation over the fluid particles (DESIGN.md, "Probes").

- Free surface at x: the highest z where the kernel sum sum_b V_b W(r - r_b) equals 1/2
  (a half-filled kernel); eta = z - h.
- Pressure (or any field) at a point: first-order MLS interpolation (the correction of
  physics/filters.py, with Shepard sum f V W / sum V W as its fallback). Shepard alone is
  biased next to a wall, where the kernel is cut: in hydrostatic water it reads rho g times
  the offset of the kernel's centroid too low (7.7 % at a plate face at h = 1.3 dp); the
  first-order correction reproduces any linear field, so the hydrostatic one exactly.
The same `Interpolator` works on the solver's arrays during a run and on VTU files after it.
Fluid behind a thin plate is invisible to a probe point (the solver's own visibility test).
The fluid is sorted by x once, so each probe only visits the particles within 2h in x.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from sphwave.kernels import Kernel, kernel_w
from sphwave.particles import FLUID
from sphwave.physics.mls import NO_MOMENTS, add_moments, mls_value
from sphwave.physics.plate import ThinPlate, visible


@njit(cache=True)
def _sums(px, pz, xs, zs, vol, values, kern: Kernel, plate):
    """(sum V W, sum f V W) at (px, pz) over the particles sorted by x in xs."""
    reach = 2.0 * kern.h
    lo = np.searchsorted(xs, px - reach)
    hi = np.searchsorted(xs, px + reach)
    s = 0.0
    sf = 0.0
    supp2 = reach * reach
    for b in range(lo, hi):
        dx = px - xs[b]
        dz = pz - zs[b]
        r2 = dx * dx + dz * dz
        if r2 >= supp2:
            continue
        if plate is not None and not visible(plate, px, pz, xs[b], zs[b], FLUID):
            continue
        vw = vol[b] * kernel_w(kern, np.sqrt(r2))
        s += vw
        sf += vw * values[b]
    return s, sf


@njit(cache=True)
def _fields(px, pz, xs, zs, vol, values, kern: Kernel, plate, out):
    """First-order MLS interpolation of `values` at each point (NaN with no fluid near)."""
    reach = 2.0 * kern.h
    supp2 = reach * reach
    for i in range(px.shape[0]):
        lo = np.searchsorted(xs, px[i] - reach)
        hi = np.searchsorted(xs, px[i] + reach)
        m = NO_MOMENTS
        for b in range(lo, hi):
            dx = px[i] - xs[b]
            dz = pz[i] - zs[b]
            r2 = dx * dx + dz * dz
            if r2 >= supp2:
                continue
            if plate is not None and not visible(plate, px[i], pz[i], xs[b], zs[b], FLUID):
                continue
            vw = vol[b] * kernel_w(kern, np.sqrt(r2))
            m = add_moments(m, vw, vw * values[b], dx, dz)
        out[i] = mls_value(m) if m[0] > 0.0 else np.nan


@njit(cache=True)
def _surface(x, z_floor, z_top, xs, zs, vol, kern: Kernel, plate, tol):
    """Highest z in [z_floor, z_top] where the kernel sum crosses 1/2 (z_floor if none)."""
    step = 0.25 * kern.h
    z_hi = z_top
    z = z_top
    while z > z_floor:
        z = max(z - step, z_floor)
        s, _ = _sums(x, z, xs, zs, vol, vol, kern, plate)
        if s >= 0.5:
            lo = z
            hi = z_hi
            while hi - lo > tol:
                mid = 0.5 * (lo + hi)
                s, _ = _sums(x, mid, xs, zs, vol, vol, kern, plate)
                if s >= 0.5:
                    lo = mid
                else:
                    hi = mid
            return 0.5 * (lo + hi)
        z_hi = z
    return z_floor


class Interpolator:
    """SPH interpolation over the fluid particles of one snapshot."""

    def __init__(self, pos: np.ndarray, rho: np.ndarray, mass: np.ndarray, kind: np.ndarray,
                 kernel: Kernel, plate: ThinPlate | None = None,
                 plate_top: tuple[float, float, float] | None = None) -> None:
        fluid = np.flatnonzero(kind == FLUID)
        order = fluid[np.argsort(pos[fluid, 0], kind="stable")]
        self._order = order
        self.xs = np.ascontiguousarray(pos[order, 0], dtype=np.float64)
        self.zs = np.ascontiguousarray(pos[order, 1], dtype=np.float64)
        self.vol = np.ascontiguousarray(mass[order] / rho[order], dtype=np.float64)
        self.kernel = kernel
        self.plate = plate
        self.plate_top = plate_top  # (x0, x1, z) of the plate's top face (Flume.plate_top)

    def free_surface(self, x: float) -> float:
        """Height z of the free surface above x (m). Over a plate, the search stops at its
        top face (a dry plate gives its top face)."""
        floor = 0.0
        top = self.plate_top
        if top is not None and top[0] <= x <= top[1]:
            floor = top[2]
        reach = 2.0 * self.kernel.h
        lo, hi = np.searchsorted(self.xs, [x - reach, x + reach])
        if hi <= lo:
            return floor
        top = self.zs[lo:hi].max() + reach
        return _surface(float(x), floor, top, self.xs, self.zs, self.vol, self.kernel,
                        self.plate, 1e-4 * self.kernel.h)

    def field(self, values: np.ndarray, x, z) -> np.ndarray | float:
        """Interpolated (first-order MLS) value of a per-particle field (an array over all
        particles, as passed to the constructor) at the points (x, z); NaN where no fluid is
        within 2h."""
        px, pz = np.broadcast_arrays(np.asarray(x, dtype=np.float64),
                                     np.asarray(z, dtype=np.float64))
        out = np.empty(px.size)
        vals = np.ascontiguousarray(values[self._order], dtype=np.float64)
        _fields(np.ascontiguousarray(px.ravel()), np.ascontiguousarray(pz.ravel()), self.xs,
                self.zs, self.vol, vals, self.kernel, self.plate, out)
        return float(out[0]) if px.ndim == 0 else out.reshape(px.shape)
