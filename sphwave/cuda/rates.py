"""The pair loop on an NVIDIA GPU (numba-cuda): continuity and momentum rates, one thread per
particle gathering over the pair list (forces.py's module docstring has the equations).

Each thread runs the very functions the CPU `prange` loop runs for one particle,
`forces.pack_one` and `forces.rates_of`, with the same pair terms: numba-cuda compiles a
Numba `njit` function called from a kernel as a device function, so the physics is written
once. An effect that is None is pruned from the device code as from the CPU code (jit.py).
Without a GPU the kernels run under numba-cuda's simulator (NUMBA_ENABLE_CUDASIM=1), which
is how the test suite checks them against the CPU loop (tests/test_cuda.py).
"""

from __future__ import annotations

from types import FunctionType

from numba import config, cuda

from sphwave import forces
from sphwave.forces import PairData, Rates
from sphwave.kernels import Kernel
from sphwave.neighbors import PairList
from sphwave.scheme import Scheme, Solids

THREADS = 128  # per block: a multiple of the warp (32)


def on_device(func, **inner):
    """`func` as a kernel calls it: the njit function itself on a GPU. Under the simulator a
    kernel's arrays are the simulator's wrappers, which a compiled function cannot take, so
    there it is `func`'s Python source, and so are the functions `inner` names (those it
    passes arrays to); the pair terms, which take numbers, stay compiled."""
    if not config.ENABLE_CUDASIM or not hasattr(func, "py_func"):
        return func
    names = {**func.py_func.__globals__, **{k: on_device(v) for k, v in inner.items()}}
    return FunctionType(func.py_func.__code__, names, func.py_func.__name__,
                        func.py_func.__defaults__, func.py_func.__closure__)


pack_one = on_device(forces.pack_one)
rates_of = on_device(forces.rates_of, _boundary_sum=forces._boundary_sum,
                     _fluid_sums=on_device(forces._fluid_sums,
                                           _larger_rate=forces._larger_rate))


@cuda.jit
def _pack_kernel(pos, vel, rho, press, mass, kind, plate, repels, x, z, u, w, rho_, p_rho2, m,
                 vol, fluid, rep, zone_, seen):
    i = cuda.grid(1)
    if i < pos.shape[0]:
        pack_one(i, pos, vel, rho, press, mass, kind, plate, repels, x, z, u, w, rho_, p_rho2,
                 m, vol, fluid, rep, zone_, seen)


@cuda.jit
def _rates_kernel(x, z, u, w, rho, p_rho2, m, vol, fluid, rep, zone_, seen, start, nbr, kern,
                  gravity, laminar, artificial, diffusion, hydrostatic, xsph, repulsion, plate,
                  acc, drho, xsph_vel, visc_rate):
    a = cuda.grid(1)
    if a < x.shape[0]:
        rates_of(a, x, z, u, w, rho, p_rho2, m, vol, fluid, rep, zone_, seen, start, nbr, kern,
                 gravity, laminar, artificial, diffusion, hydrostatic, xsph, repulsion, plate,
                 acc, drho, xsph_vel, visc_rate)


def blocks(n: int) -> int:
    """Blocks of THREADS that cover n particles."""
    return (n + THREADS - 1) // THREADS


def compute_rates_cuda(pos, vel, rho, press, mass, kind, pairs: PairList, kern: Kernel,
                       scheme: Scheme, solids: Solids, out: Rates, work: PairData,
                       visc_rate: bool = True) -> None:
    """forces.compute_rates with every array on the device (cuda.to_device or
    cuda.device_array; `work` and `out` too): fills `out` there."""
    n = pos.shape[0]
    repels = 0 if scheme.repulsion is None else scheme.repulsion.kinds
    _pack_kernel[blocks(n), THREADS](pos, vel, rho, press, mass, kind, solids.plate, repels,
                                     *work)
    _rates_kernel[blocks(n), THREADS](
        *work, *pairs, kern, scheme.gravity, scheme.laminar, scheme.artificial,
        scheme.diffusion, scheme.hydrostatic, scheme.xsph, scheme.repulsion, solids.plate,
        out.acc, out.drho, out.xsph, out.visc_rate if visc_rate else None)
