import os

# the GPU kernels run under numba-cuda's simulator unless told otherwise; read when Numba is
# first imported, so before anything below imports it
os.environ.setdefault("NUMBA_ENABLE_CUDASIM", "1")

import h5py
import numpy as np

from sphwave.particles import FLUID

os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")


def pytest_addoption(parser):
    parser.addoption("--pair-precision", choices=("float64", "float32"), default=None,
                     help="run every solver's pair loop in this precision, whatever its scene "
                     "names (issue 36: the still-water, plate and hard-case tests, unchanged, "
                     "in float32; docs/developing.md)")


def pytest_configure(config):
    if config.getoption("--pair-precision") == "float32":
        from sphwave import precision

        # every solver looks its scene's precision up here (Solver.__post_init__)
        precision.PRECISIONS["float64"] = np.float32


class SpeedLog:
    """A callback: appends (t, largest fluid speed) to `out` on `schedule`."""

    def __init__(self, out: list, schedule) -> None:
        self.schedule = schedule
        self.out = out

    def __call__(self, sim) -> None:
        p = sim.solver.particles
        f = p.kind == FLUID
        self.out.append((sim.t, float(np.sqrt((p.vel[f] ** 2).sum(axis=1)).max())))


def h5_datasets(path) -> dict[str, np.ndarray]:
    """Every dataset of an HDF5 file by its path inside the file."""
    found = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, o: found.__setitem__(n, o[()])
                     if isinstance(o, h5py.Dataset) else None)
    return found


def wavenumber_by_bisection(omega: float, depth: float, gravity: float = 9.81) -> float:
    """k with omega^2 = g k tanh kh, by bisection: a reference independent of
    theory/linear.py's Newton iteration."""
    import math

    lo, hi = 1e-9, 1e3
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if gravity * mid * math.tanh(mid * depth) < omega**2 else (lo, mid)
    return 0.5 * (lo + hi)
