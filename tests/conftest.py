import os

# the GPU kernels run under numba-cuda's simulator unless told otherwise; read when Numba is
# first imported, so before anything below imports it
os.environ.setdefault("NUMBA_ENABLE_CUDASIM", "1")
# each of pytest-xdist's workers (pyproject.toml) gets its share of the cores, and so do the
# sphwave processes its tests start: Numba's parallel loops run about ten times slower
# oversubscribed. Numba reads this when first imported.
if (_workers := int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))) > 1:
    os.environ["NUMBA_NUM_THREADS"] = str(max(1, (os.cpu_count() or 1) // _workers))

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


# the test files that take longest (a minute or more on 2 cores), handed to pytest-xdist's
# workers first so that neither is left running one of them alone at the end
LONGEST_FIRST = ("test_readme.py", "test_hard_cases.py", "test_compiled_once.py",
                 "test_sweeps.py", "test_checkpoint.py", "test_plate.py", "test_cuda.py")


def pytest_collection_modifyitems(config, items):
    rank = {name: i for i, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))  # stable: file order kept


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
