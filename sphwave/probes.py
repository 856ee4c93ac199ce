"""Probes by SPH-kernel interpolation over the fluid particles (DESIGN.md, "Probes").

- Free surface at x: the highest z where the kernel sum sum_b V_b W(r - r_b) equals 1/2
  (a half-filled kernel); eta = z - h.
- Pressure (or any field) at a point: Shepard-normalised sum_b f_b V_b W / sum_b V_b W.
The same `Interpolator` works on the solver's arrays during a run and on VTU files after it.
Fluid behind a thin plate is invisible to a probe point (the solver's own visibility test).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from sphwave.kernels import Kernel, kernel_w
from sphwave.particles import FLUID
from sphwave.physics.plate import ThinPlate, visible


@njit(cache=True)
def _sums(px, pz, pos, vol, values, kern: Kernel, plate):
    """(sum V W, sum f V W) at the point (px, pz) over the given particles."""
    s = 0.0
    sf = 0.0
    supp2 = 4.0 * kern.h * kern.h
    for b in range(pos.shape[0]):
        dx = px - pos[b, 0]
        dz = pz - pos[b, 1]
        r2 = dx * dx + dz * dz
        if r2 >= supp2:
            continue
        if plate is not None and not visible(plate, px, pz, pos[b, 0], pos[b, 1], FLUID):
            continue
        vw = vol[b] * kernel_w(kern, np.sqrt(r2))
        s += vw
        sf += vw * values[b]
    return s, sf


@njit(cache=True)
def _surface(x, z_floor, z_top, pos, vol, kern: Kernel, plate, tol):
    """Highest z in [z_floor, z_top] where the kernel sum crosses 1/2 (z_floor if none)."""
    dummy = np.zeros(pos.shape[0])
    step = 0.25 * kern.h
    z_hi = z_top
    z = z_top
    while z > z_floor:
        z = max(z - step, z_floor)
        s, _ = _sums(x, z, pos, vol, dummy, kern, plate)
        if s >= 0.5:
            lo = z
            hi = z_hi
            while hi - lo > tol:
                mid = 0.5 * (lo + hi)
                s, _ = _sums(x, mid, pos, vol, dummy, kern, plate)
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
                 plate_box: tuple[float, float, float, float] | None = None) -> None:
        fluid = kind == FLUID
        self.pos = np.ascontiguousarray(pos[fluid, :2], dtype=np.float64)
        self.vol = np.ascontiguousarray(mass[fluid] / rho[fluid], dtype=np.float64)
        self.fluid = fluid
        self.kernel = kernel
        self.plate = plate
        self.plate_box = plate_box

    def _near(self, x: float, z: float | None = None) -> np.ndarray:
        reach = 2.0 * self.kernel.h
        m = np.abs(self.pos[:, 0] - x) < reach
        if z is not None:
            m &= np.abs(self.pos[:, 1] - z) < reach
        return np.flatnonzero(m)

    def free_surface(self, x: float) -> float:
        """Height z of the free surface above x (m). Over a plate, the search stops at its
        top face (a dry plate gives its top face)."""
        idx = self._near(x)
        floor = 0.0
        box = self.plate_box
        if box is not None and box[0] - 0.5 * self.kernel.h <= x <= box[1] + 0.5 * self.kernel.h:
            floor = box[3]
        if idx.size == 0:
            return floor
        pos = self.pos[idx]
        top = pos[:, 1].max() + 2.0 * self.kernel.h
        return _surface(x, floor, top, pos, self.vol[idx], self.kernel, self.plate,
                        1e-4 * self.kernel.h)

    def kernel_sum(self, x: float, z: float) -> float:
        idx = self._near(x, z)
        s, _ = _sums(x, z, self.pos[idx], self.vol[idx], self.vol[idx], self.kernel, self.plate)
        return s

    def field(self, values: np.ndarray, x: float, z: float) -> float:
        """Shepard-normalised value of a per-particle field (all particles' array) at (x, z);
        NaN where no fluid is within reach."""
        idx = self._near(x, z)
        vals = np.ascontiguousarray(values[self.fluid][idx], dtype=np.float64)
        s, sf = _sums(x, z, self.pos[idx], self.vol[idx], vals, self.kernel, self.plate)
        return sf / s if s > 0.0 else float("nan")
