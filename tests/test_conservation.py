"""What the pair loop must conserve, whatever the particles' disorder: momentum (every pair
force is equal and opposite), Galilean invariance (a uniform translation changes no rate),
the viscous term's physics (nu times the Laplacian of the velocity), and the EOS's elastic
energy (the work of compression, de/drho = p / rho^2)."""

from __future__ import annotations

import numpy as np
import pytest

from sphwave.forces import Rates, compute_rates
from sphwave.kernels import make_kernel
from sphwave.neighbors import (
    Neighbours,
    build_pairs,
    cell_of_particles,
    counting_sort,
    make_grid,
)
from sphwave.particles import FLUID
from sphwave.physics.diffusion import FourtakasCorrection, MolteniColagrossi
from sphwave.physics.eos import TaitEOS, tait_pressure
from sphwave.physics.viscosity import LaminarViscosity, MonaghanArtificialViscosity
from sphwave.physics.xsph import XSPH
from sphwave.scheme import Scheme, Solids

DP, RHO0, C0, G = 0.01, 1000.0, 14.0, 9.81
EOS = TaitEOS(RHO0, C0, 7.0)


def patch(disorder: float = 0.25, nx: int = 16, nz: int = 12, seed: int = 3):
    """A fluid-only block with its lattice disordered by up to `disorder` spacings, random
    velocities (up to 0.3 m/s) and densities (1 %), sorted into cells."""
    rng = np.random.default_rng(seed)
    xs, zs = np.meshgrid(DP * (0.5 + np.arange(nx)), DP * (0.5 + np.arange(nz)))
    pos = np.column_stack([xs.ravel(), zs.ravel()])
    pos += rng.uniform(-disorder * DP, disorder * DP, pos.shape)
    vel = rng.uniform(-0.3, 0.3, pos.shape)
    rho = RHO0 * (1.0 + rng.uniform(-0.01, 0.01, len(pos)))
    mass = RHO0 * DP * DP * (1.0 + rng.uniform(-0.05, 0.05, len(pos)))
    return pos, vel, rho, mass


def rates(pos, vel, rho, mass, kern, laminar=None, artificial=None, diffusion=None,
          xsph=None, gravity=G, press=None, hydrostatic=None):
    """compute_rates on these particles; (acc, drho, xsph velocity) in the input order."""
    n = len(rho)
    grid = make_grid(pos[:, 0].min() - 1, pos[:, 0].max() + 1, pos[:, 1].min() - 1,
                     pos[:, 1].max() + 1, 2.0 * kern.h)
    cells = cell_of_particles(pos, grid)
    order, start = counting_sort(cells, grid.ncells)
    if press is None:
        press = np.empty(n)
        tait_pressure(EOS, rho, press)
    kind = np.full(n, FLUID, dtype=np.int8)
    acc, drho, xv, vr = np.zeros((n, 2)), np.zeros(n), np.zeros((n, 2)), np.zeros(n)
    args = [np.ascontiguousarray(a[order]) for a in (pos, vel, rho, press, mass, kind)]
    scheme = Scheme(gravity, laminar, artificial, diffusion, xsph, hydrostatic=hydrostatic)
    nbrs = Neighbours(cells[order], start, grid.nx, grid.nz)
    pairs = build_pairs(args[0], args[5] == FLUID, nbrs, 2.0 * kern.h)
    compute_rates(*args, pairs, kern, scheme, Solids(), Rates(acc, drho, xv, vr))
    back = np.empty(n, dtype=np.int64)
    back[order] = np.arange(n)
    return acc[back], drho[back], xv[back]


def all_effects(h):
    return {"laminar": LaminarViscosity(1e-6),
            "artificial": MonaghanArtificialViscosity(0.1, C0, h),
            "diffusion": MolteniColagrossi(0.1, h, C0),
            "hydrostatic": FourtakasCorrection(RHO0 * G / C0**2, RHO0, 7.0),
            "xsph": XSPH(0.5)}


@pytest.mark.parametrize("name", ["cubic", "wendland"])
def test_pair_forces_conserve_momentum(name):
    """sum_a m_a a_a = -M g e_z: every pair term (pressure, laminar and artificial viscosity)
    is antisymmetric in (a, b), so the internal forces cancel to round-off. The bar is 1e-12
    of sum |m a|, the size of a rounding error on each of the ~10^4 pair terms."""
    pos, vel, rho, mass = patch()
    kern = make_kernel(name, 2.0 * DP)
    acc, _, _ = rates(pos, vel, rho, mass, kern, **all_effects(kern.h))
    total = (mass[:, None] * acc).sum(axis=0)
    internal = mass[:, None] * (acc + [0.0, G])
    scale = np.abs(internal).sum()
    assert scale > mass.sum() * G  # the pair forces are not trivially small
    np.testing.assert_allclose(total, [0.0, -mass.sum() * G], rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("name", ["cubic", "wendland"])
def test_uniform_translation_changes_no_rate(name):
    """Adding one velocity to every particle: the continuity rate, the viscous forces and
    the XSPH correction depend on velocity differences only, so every rate is as at rest
    (to round-off on the differences, 1e-12 of each rate's scale)."""
    pos, _, rho, mass = patch()
    kern = make_kernel(name, 2.0 * DP)
    still = np.zeros_like(pos)
    moving = np.broadcast_to([0.7, -0.2], pos.shape).copy()
    a0, d0, x0 = rates(pos, still, rho, mass, kern, **all_effects(kern.h))
    a1, d1, x1 = rates(pos, moving, rho, mass, kern, **all_effects(kern.h))
    np.testing.assert_allclose(a1, a0, rtol=0, atol=1e-12 * np.abs(a0).max())
    np.testing.assert_allclose(d1, d0, rtol=0, atol=1e-12 * np.abs(d0).max())
    np.testing.assert_allclose(x1, x0, rtol=0, atol=1e-12)
    # and with no diffusion the continuity rate of a translating block is exactly zero
    _, d2, _ = rates(pos, moving, rho, mass, kern)
    assert np.abs(d2).max() < 1e-12


def test_laminar_viscosity_is_nu_times_the_laplacian():
    """u = a z^2 on a regular lattice with no pressure and no gravity: the Lo & Shao term
    gives nu d2u/dz2 = 2 a nu at particles whose kernel is full. Its error on a lattice is
    the eta^2 = 0.01 h^2 regulariser (the nearest pairs, r = dp, weigh 1/(1 + 0.04)) and the
    lattice sum: measured 1.5 % low at h = 2 dp, so the bar is 3 % (removing the term, or
    doubling nu, misses it by 100 %)."""
    pos, _, _, _ = patch(disorder=0.0, nx=20, nz=20)
    rho = np.full(len(pos), RHO0)
    mass = np.full(len(pos), RHO0 * DP * DP)
    a, nu = 50.0, 1e-3
    vel = np.column_stack([a * pos[:, 1] ** 2, np.zeros(len(pos))])
    kern = make_kernel("wendland", 2.0 * DP)
    acc, _, _ = rates(pos, vel, rho, mass, kern, laminar=LaminarViscosity(nu), gravity=0.0,
                      press=np.zeros(len(pos)))
    reach = 2.0 * kern.h
    inner = ((pos > reach) & (pos < 20 * DP - reach)).all(axis=1)
    assert inner.sum() > 50
    np.testing.assert_allclose(acc[inner, 0], 2.0 * a * nu, rtol=0.03)
    np.testing.assert_allclose(acc[inner, 1], 0.0, atol=1e-6 * a * nu)


def test_elastic_energy_is_the_work_of_compression():
    """de/drho = p / rho^2 (central differences, step 1e-3 kg/m^3: error ~1e-9 relative), and
    e = 0 at rho0."""
    rho = np.linspace(950.0, 1050.0, 41)
    step = 1e-3
    de = (EOS.elastic_energy(rho + step) - EOS.elastic_energy(rho - step)) / (2 * step)
    p = np.empty_like(rho)
    tait_pressure(EOS, rho, p)
    np.testing.assert_allclose(de, p / rho**2, rtol=1e-6, atol=1e-9 * EOS.b / RHO0**2)
    assert EOS.elastic_energy(np.array([RHO0]))[0] == 0.0


def test_the_fluids_energies_are_the_sums_written_out():
    """probes.energies against the sums written out term by term in plain Python, on random
    particles of every kind (only the fluid counts)."""
    from sphwave.probes import energies

    rng = np.random.default_rng(7)
    n = 501
    pos, vel = rng.normal(size=(n, 2)), rng.normal(size=(n, 2))
    mass, kind = rng.uniform(0.1, 2.0, n), rng.integers(0, 5, n).astype(np.int8)
    kinetic = potential = 0.0
    for i in range(n):
        if kind[i] == FLUID:
            kinetic += 0.5 * mass[i] * (vel[i, 0] ** 2 + vel[i, 1] ** 2)
            potential += mass[i] * 9.81 * pos[i, 1]
    # summed in another order: round-off of a few ulps of the sums of |terms| (about 1e3)
    assert energies(pos, vel, mass, kind, 9.81) == pytest.approx((kinetic, potential),
                                                                 rel=0, abs=1e-11)
