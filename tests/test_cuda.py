"""The GPU kernels (sphwave/cuda/rates.py) against the CPU loop, under numba-cuda's simulator
(conftest.py sets NUMBA_ENABLE_CUDASIM=1; on a machine with a GPU, NUMBA_ENABLE_CUDASIM=0
runs them on it).

The patch of test_reference.py: fluid, walls, a moving piston and a thin plate, every pair
effect on. Both backends sum the same terms in the same order, the CPU loop with FMA
contraction and reassociation (jit.FASTMATH), the simulator in plain Python floats: each
rate agrees to 1e-12 of the sum of its terms' magnitudes, the round-off of ~50 float64 terms
being ~1e-14 of it."""

from __future__ import annotations

import numpy as np
import pytest

cuda = pytest.importorskip("numba.cuda")  # numba-cuda: pip install ".[cuda]"

from test_reference import G, every_effect_patch  # noqa: E402

from sphwave.cuda.rates import compute_rates_cuda  # noqa: E402
from sphwave.forces import PairData, Rates, compute_rates  # noqa: E402
from sphwave.neighbors import PairList  # noqa: E402
from sphwave.particles import FLUID  # noqa: E402


@pytest.mark.parametrize("visc_rate", [True, False])
def test_the_gpu_rates_are_the_cpu_loops(visc_rate):
    args, pairs, kern, scheme, solids, ref = every_effect_patch()
    n = len(args[2])
    cpu = Rates(np.zeros((n, 2)), np.zeros(n), np.zeros((n, 2)), np.full(n, -1.0))
    compute_rates(*args, pairs, kern, scheme, solids, cpu, visc_rate=visc_rate)

    on = cuda.to_device
    dev = Rates(*(on(np.zeros_like(a)) for a in cpu[:3]), on(np.full(n, -1.0)))
    work = PairData(*(on(a) for a in PairData.empty(n)))
    compute_rates_cuda(*(on(a) for a in args), PairList(*(on(a) for a in pairs)), kern, scheme,
                       solids, dev, work, visc_rate=visc_rate)
    gpu = Rates(*(a.copy_to_host() for a in dev))

    fluid = args[5] == FLUID
    scales = {"acc": np.stack([ref["ax"][1], ref["az"][1]], axis=1),
              "drho": ref["drho"][1], "xsph": np.stack([ref["xu"][1], ref["xw"][1]], axis=1)}
    for name, scale in scales.items():
        c, g = getattr(cpu, name), getattr(gpu, name)
        assert np.all(np.abs(g - c) <= 1e-12 * np.maximum(scale, 1e-30)), name
    assert np.array_equal(gpu.visc_rate, cpu.visc_rate)  # whole RATE_UNITs (forces.py)
    assert (gpu.visc_rate == -1.0).all() != visc_rate  # written only when asked for
    assert np.abs(gpu.acc[fluid, 1] + G).max() > 0.0 and np.abs(gpu.drho).max() > 0.0
