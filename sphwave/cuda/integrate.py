"""The time step on an NVIDIA GPU (numba-cuda): the symplectic predictor and corrector, the
Verlet density update's second half, the Tait pressure and the Monaghan & Kos time step, one
thread per particle, each running the function the CPU loop runs for that particle
(integrate.py and physics/eos.py have the equations)."""

from __future__ import annotations

import math

from numba import cuda

from sphwave import integrate
from sphwave.cuda.rates import THREADS, blocks, on_device
from sphwave.physics import eos as eos_module
from sphwave.physics.eos import TaitEOS
from sphwave.scheme import DensityFloor

predict_one = on_device(integrate.predict_one)
correct_one = on_device(integrate.correct_one)
close_one = on_device(integrate.close_one)
dt_limits = on_device(integrate.dt_limits)
tait7 = on_device(eos_module.tait7)
tait = on_device(eos_module.tait)


@cuda.jit
def _predict(pos, vel, rho, kind, acc, drho, xsph, dt, floor, pos_n, vel_n, rho_n):
    i = cuda.grid(1)
    if i < rho.shape[0]:
        predict_one(i, pos, vel, rho, kind, acc, drho, xsph, dt, floor, pos_n, vel_n, rho_n)


@cuda.jit
def _correct(pos, vel, rho, kind, acc, drho, xsph, dt, floor, pos_n, vel_n, rho_n, midpoint):
    i = cuda.grid(1)
    if i < rho.shape[0]:
        correct_one(i, pos, vel, rho, kind, acc, drho, xsph, dt, floor, pos_n, vel_n, rho_n,
                    midpoint)


@cuda.jit
def _close(rho, kind, drho, dt, floor):
    i = cuda.grid(1)
    if i < rho.shape[0]:
        close_one(i, rho, kind, drho, dt, floor)


@cuda.jit
def _pressure(b, inv_rho0, gamma, rho, out):
    i = cuda.grid(1)
    if i < rho.shape[0]:
        out[i] = tait7(b, inv_rho0, rho[i]) if gamma == 7.0 else tait(b, inv_rho0, gamma,
                                                                       rho[i])


@cuda.jit
def _dt_limit(acc, visc_rate, kind, h, c0, out):
    i = cuda.grid(1)
    if i < out.shape[0]:
        dt_f, dt_c = dt_limits(i, acc, visc_rate, kind, h, c0)
        out[i] = min(dt_f, dt_c)


@cuda.reduce
def _smallest(a, b):
    return min(a, b)


def predictor(pos, vel, rho, kind, acc, drho, xsph, dt: float, floor: DensityFloor, pos_n,
              vel_n, rho_n) -> None:
    """integrate.predictor on device arrays."""
    _predict[blocks(rho.shape[0]), THREADS](pos, vel, rho, kind, acc, drho, xsph, dt, floor,
                                            pos_n, vel_n, rho_n)


def corrector(pos, vel, rho, kind, acc, drho, xsph, dt: float, floor: DensityFloor, pos_n,
              vel_n, rho_n, midpoint: bool) -> None:
    """integrate.corrector on device arrays."""
    _correct[blocks(rho.shape[0]), THREADS](pos, vel, rho, kind, acc, drho, xsph, dt, floor,
                                            pos_n, vel_n, rho_n, midpoint)


def close_density(rho, kind, drho, dt: float, floor: DensityFloor) -> None:
    """integrate.close_density on device arrays."""
    _close[blocks(rho.shape[0]), THREADS](rho, kind, drho, dt, floor)


def tait_pressure(eos: TaitEOS, rho, out) -> None:
    """physics.eos.tait_pressure on device arrays."""
    b = eos.c0 * eos.c0 * eos.rho0 / eos.gamma
    _pressure[blocks(rho.shape[0]), THREADS](b, 1.0 / eos.rho0, eos.gamma, rho, out)


def stable_dt(acc, visc_rate, kind, h: float, c0: float, cfl: float, scratch) -> float:
    """integrate.stable_dt on device arrays (`scratch`: a device array of n floats); the
    smallest limit by a reduction on the device, so only one number comes back."""
    _dt_limit[blocks(scratch.shape[0]), THREADS](acc, visc_rate, kind, h, c0, scratch)
    return cfl * float(_smallest(scratch, init=math.inf))
