"""A Solver whose state lives on an NVIDIA GPU (numba-cuda): `sphwave run --device cuda`.

The step is solver.Solver's, piece by piece on the device: the Tait pressure, the pair loop
(cuda/rates.py), the predictor and corrector, the density's second half and the time step
(cuda/integrate.py), the density filter and the walls' ghost-node passes
(cuda/densities.py), the piston's particles and the damping zone (here). The particle state,
the rates and the pair list stay on the device between steps.

What still runs on the host: the cell sort and the pair list (`sort`), every few hundred
steps when the skin is used up: the state comes back, is sorted by solver.Solver.sort, and
goes up again. And the piston's X(t) and U(t), two numbers a step. Settling's damping runs
here too (`damp_fluid`), so a settling step brings nothing back.

The host arrays (`particles`, `press`, `out`, ...) are made current by `sync_host()`, which
the Simulation calls before its events and at the end of a run; code that writes them calls
`host_changed()`, and the next piece of a step uploads them first (solver.py).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
from numba import cuda

from sphwave.cuda import densities, integrate
from sphwave.cuda.rates import THREADS, blocks, compute_rates_cuda, on_device
from sphwave.forces import PairData, Rates
from sphwave.neighbors import Neighbours, PairList, moved_one
from sphwave.particles import FLUID, MOVING
from sphwave.physics import damping
from sphwave.physics.filters import MLSFilter
from sphwave.solver import Solver

_moved_one = on_device(moved_one)
_damp_one = on_device(damping.damp_one)

# the arrays a step works on, by where the host keeps them
PARTICLE_ARRAYS = ("pos", "vel", "rho", "mass", "kind", "pos0", "mirror", "ghost")
SOLVER_ARRAYS = ("press", "_pos_n", "_vel_n", "_rho_n", "_near_surface", "_pos_sorted",
                 "cell", "cell_start")


def gpu_available() -> bool:
    """Whether numba-cuda sees a GPU (or runs its simulator, NUMBA_ENABLE_CUDASIM=1)."""
    try:
        return bool(cuda.is_available())
    except Exception:  # a driver that fails to load: no GPU to use
        return False


@cuda.jit
def _place(pos, vel, pos0, kind, x, u):
    i = cuda.grid(1)
    if i < pos.shape[0] and kind[i] == MOVING:
        pos[i, 0] = pos0[i, 0] + x
        vel[i, 0] = u


@cuda.jit
def _moved(pos, since, distance, out):
    i = cuda.grid(1)
    if i < pos.shape[0]:
        out[i] = _moved_one(i, pos, since, distance)


@cuda.reduce
def _most(a, b):
    return max(a, b)


@cuda.jit
def _divide_fluid(vel, kind, divisor):
    i = cuda.grid(1)
    if i < vel.shape[0] and kind[i] == FLUID:
        vel[i, 0] /= divisor
        vel[i, 1] /= divisor


@cuda.jit
def _damp(pos, vel, kind, zone, dt):
    i = cuda.grid(1)
    if i < pos.shape[0]:
        _damp_one(i, pos, vel, kind, zone, dt)


class CudaSolver(Solver):
    """solver.Solver with its state on the GPU (see the module docstring)."""

    def __post_init__(self) -> None:
        self.dev = SimpleNamespace()
        self._device_current = False  # whether the device holds the latest state
        self._host_current = True
        super().__post_init__()

    # -- where the state lives -----------------------------------------------------------
    def host_changed(self) -> None:
        self._device_current = False
        self._host_current = True

    def sync_host(self) -> None:
        if self._host_current:
            return
        d, p = self.dev, self.particles
        for name in ("pos", "vel", "rho"):
            getattr(d, name).copy_to_host(getattr(p, name))
        for name in ("press", "_pos_n", "_vel_n", "_rho_n", "_near_surface"):
            getattr(d, name).copy_to_host(getattr(self, name))
        for host, dev in zip(self.out, d.out, strict=True):
            dev.copy_to_host(host)
        self._host_current = True

    def _on_device(self) -> SimpleNamespace:
        """The device arrays, uploaded from the host first when the host's are newer."""
        if not self._device_current:
            self._upload()
        self._host_current = False  # what follows changes the device's copy
        return self.dev

    def _upload(self) -> None:
        d, p, n = self.dev, self.particles, self.particles.n
        for name in PARTICLE_ARRAYS:
            setattr(d, name, cuda.to_device(np.ascontiguousarray(getattr(p, name))))
        for name in SOLVER_ARRAYS:
            setattr(d, name, cuda.to_device(np.ascontiguousarray(getattr(self, name))))
        d.out = Rates(*(cuda.to_device(a) for a in self.out))
        d.pairs = PairList(*(cuda.to_device(a) for a in self.pairs))
        d.work = PairData(*(cuda.device_array_like(a) for a in self._work))
        d.scratch = cuda.device_array(n)
        d.flags = cuda.device_array(n, dtype=np.int64)
        d.surface_walls = cuda.to_device(np.flatnonzero(self._near_surface))
        self._device_current = True

    # -- pieces of a step ------------------------------------------------------------------
    def move_boundaries(self, t: float) -> None:
        piston = self.piston
        if piston.held_at is not None or piston.motion is None:
            return
        if not self._device_current:  # the host's copy is the newer: move it there
            super().move_boundaries(t)
            return
        d = self._on_device()
        n = self.particles.n
        _place[blocks(n), THREADS](d.pos, d.vel, d.pos0, d.kind, piston.motion.position(t),
                                   piston.motion.velocity(t))

    def damp_fluid(self, divisor: float) -> None:
        """Settling's damping on the device: without it every settling step brought the
        state back and sent it up again."""
        d = self._on_device()
        _divide_fluid[blocks(self.particles.n), THREADS](d.vel, d.kind, divisor)

    def sort(self) -> None:
        """solver.Solver.sort on the host, the state brought back first and sent up after."""
        self.sync_host()
        super().sort()
        self.host_changed()

    def rates(self, visc_rate: bool = True) -> None:
        d = self._on_device()
        n = self.particles.n
        _moved[blocks(n), THREADS](d.pos, d._pos_sorted, 0.5 * self._skin, d.flags)
        if _most(d.flags, init=0) > 0:
            self.sort()
            d = self._on_device()
        integrate.tait_pressure(self.eos, d.rho, d.press)
        compute_rates_cuda(d.pos, d.vel, d.rho, d.press, d.mass, d.kind, d.pairs,
                           self.pair_kernel, self.pair_scheme, self.solids, d.out, d.work,
                           visc_rate)

    def _neighbours(self) -> Neighbours:
        d = self._on_device()
        return Neighbours(d.cell, d.cell_start, self.grid.nx, self.grid.nz)

    def filter_density(self) -> None:
        d = self._on_device()
        out = cuda.device_array_like(d.rho)
        densities.filter_density(d.pos, d.rho, d.mass, d.kind, self._neighbours(), self.kernel,
                                 isinstance(self.scheme.density_filter, MLSFilter),
                                 self.solids.plate, out)
        d.rho = out

    def reset_walls(self, into: np.ndarray | None = None) -> None:
        d = self._on_device()
        reset = cuda.device_array_like(d.rho)
        reset.copy_to_device(d.rho)
        densities.wall_density(d.pos, d.mirror, d.ghost, d.rho, d.mass, d.kind, d.cell_start,
                               self.grid, self.kernel, self.solids.plate, self.solids.ghosted,
                               self.scheme.walls, reset, d._near_surface)
        if into is None:
            d.rho = reset
        # the per-step pass's walls: their indices, found on the host (a reset is rare)
        d._near_surface.copy_to_host(self._near_surface)
        d.surface_walls = cuda.to_device(np.flatnonzero(self._near_surface))

    def open_surface_walls(self) -> None:
        d = self._on_device()
        if d.surface_walls.shape[0] == 0:
            return
        reset = cuda.device_array_like(d.rho)
        reset.copy_to_device(d.rho)
        densities.surface_density(d.surface_walls, d.pos, d.mirror, d.rho, d.mass, d.kind,
                                  d.cell_start, self.grid, self.kernel, self.solids.plate,
                                  self.scheme.walls, reset)
        d.rho = reset

    def stable_dt(self) -> float:
        d = self._on_device()
        return integrate.stable_dt(d.out.acc, d.out.visc_rate, d.kind, self.kernel.h,
                                   self.eos.c0, self.cfl, d.scratch)

    def damp(self, dt: float) -> None:
        d = self._on_device()
        _damp[blocks(self.particles.n), THREADS](d.pos, d.vel, d.kind, self.damping, dt)

    def predict(self, dt: float) -> None:
        d = self._on_device()
        integrate.predictor(d.pos, d.vel, d.rho, d.kind, d.out.acc, d.out.drho, d.out.xsph, dt,
                            self.solids.floor, d._pos_n, d._vel_n, d._rho_n)

    def correct(self, dt: float, midpoint: bool) -> None:
        d = self._on_device()
        integrate.corrector(d.pos, d.vel, d.rho, d.kind, d.out.acc, d.out.drho, d.out.xsph, dt,
                            self.solids.floor, d._pos_n, d._vel_n, d._rho_n, midpoint)

    def close_density(self, dt: float) -> None:
        d = self._on_device()
        integrate.close_density(d.rho, d.kind, d.out.drho, dt, self.solids.floor)
        integrate.tait_pressure(self.eos, d.rho, d.press)
