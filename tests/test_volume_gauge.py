"""The free surface by the water's volume (probes.volume_surface): exact on the lattice up
to the walls and over a plate, and a stretched column's crest read to the Gaussian's own
smoothing, against references written here by brute-force quadrature."""

import numpy as np
import pytest

from sphwave.build import build_geometry
from sphwave.kernels import make_kernel
from sphwave.particles import FLUID
from sphwave.probes import Cloud, volume_surface
from sphwave.scene import scene_from_dict
from sphwave.solver import flume_grid


def _lattice(scene_dict):
    scene = scene_from_dict(scene_dict)
    particles, flume, _ = build_geometry(scene)
    kern = make_kernel(scene.physics.kernel, scene.resolution.coefh * scene.resolution.dp)
    grid = flume_grid(particles.pos, flume, kern.h)
    return particles, flume, grid


@pytest.mark.parametrize("plate", [None, "B", "A"])
def test_the_lattice_reads_the_still_level_everywhere(plate):
    """At t = 0 the fluid's cells tile the flume between the solids, so the column's volume
    plus the plate's thickness is the depth to round-off, at the walls and over the
    plate's ends too."""
    d = {"domain": {"length": 1.0}, "resolution": {"dp": 0.02}}
    if plate:
        d["plate"] = {"position": plate, "start": 0.4, "length": 0.3, "thickness": 0.04}
    p, flume, grid = _lattice(d)
    cloud = Cloud.of_arrays(p.pos, p.rho, p.mass, p.kind, grid)
    dp = 0.02
    for x in (dp / 4, dp, 0.1, 0.39, 0.4, 0.55, 0.7, 0.71, 1.0 - dp, 1.0 - dp / 4):
        assert volume_surface(cloud, flume, x) == pytest.approx(flume.depth, abs=1e-12)


def test_a_stretched_column_s_crest_is_read_to_the_gaussian_smoothing():
    """Columns one spacing wide whose depth follows h + H sech^2(k (x - xc)), each stretched
    over the lattice's row count (the Lagrangian picture under a crest): the reading equals
    the column depths smoothed by the Gaussian of width dp (a reference by quadrature on
    dp / 2e5), and at the crest falls short of h + H by about (k dp)^2 H (the Gaussian's
    sigma^2 |eta''| / 2 plus the cells' dp^2 |eta''| / 24, eta'' = -2 k^2 H at the crest)."""
    p, flume, grid = _lattice({"domain": {"length": 2.0}, "resolution": {"dp": 0.02}})
    dp, h, big, k, xc = 0.02, flume.depth, 0.05, 3.0, 1.0 + 0.01
    f = p.kind == FLUID
    cols = np.unique(np.round(p.pos[f, 0], 12))
    depth = h + big / np.cosh(k * (cols - xc)) ** 2
    rows = int(round(h / dp))
    x = np.repeat(cols, rows)
    z = (np.tile(np.arange(rows) + 0.5, cols.size) / rows) * np.repeat(depth, rows)
    vol = np.repeat(depth * dp / rows, rows)
    solid = ~f
    pos = np.vstack([np.column_stack([x, z]), p.pos[solid]])
    rho = np.concatenate([np.full(x.size, 1000.0), p.rho[solid]])
    mass = np.concatenate([1000.0 * vol, p.mass[solid]])
    kind = np.concatenate([np.full(x.size, FLUID, dtype=p.kind.dtype), p.kind[solid]])
    cloud = Cloud.of_arrays(pos, rho, mass, kind, grid)

    def reference(x0):  # the piecewise-constant column depth smoothed, brute force; the
        # sum over a step function is first order in its spacing: 5e-9 m on dp / 2e5
        s = np.linspace(x0 - 5 * dp, x0 + 5 * dp, 2_000_001)
        j = np.clip(np.searchsorted(cols + 0.5 * dp, s), 0, cols.size - 1)
        w = np.exp(-0.5 * ((s - x0) / dp) ** 2)
        return float((depth[j] * w).sum() / w.sum())

    for x0 in (0.8, 0.95, xc, 1.05, 1.3):
        assert volume_surface(cloud, flume, x0) == pytest.approx(reference(x0), abs=1e-6 * big)
    shortfall = (h + big - volume_surface(cloud, flume, xc)) / big
    expected = (k * dp) ** 2 * (1.0 + 1.0 / 12.0)
    # the next terms are (k dp)^2 = 0.4 % of these (measured: 0.00387 against 0.00390)
    assert shortfall == pytest.approx(expected, rel=0.05)
