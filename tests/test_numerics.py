"""Numerics that pin the method: MLS exactness, symplectic order, the time-step rule."""

import math

import numpy as np
import pytest

from sphwave.integrate import close_density, corrector, predictor
from sphwave.kernels import make_kernel
from sphwave.neighbors import cell_of_particles, counting_sort, make_grid
from sphwave.particles import FIXED, FLUID
from sphwave.physics.filters import filter_density
from sphwave.run import make_simulation
from sphwave.scene import scene_from_dict


@pytest.mark.parametrize("name", ["cubic", "wendland"])
def test_mls_filter_reproduces_a_linear_density_exactly(name):
    """First-order MLS is exact for linear fields, also where the kernel is cut (the block's
    edges and corners) - to round-off."""
    dp = 0.01
    xs, zs = np.meshgrid(dp * (0.5 + np.arange(20)), dp * (0.5 + np.arange(12)))
    pos = np.column_stack([xs.ravel(), zs.ravel()])
    rng = np.random.default_rng(1)
    pos += rng.uniform(-0.2 * dp, 0.2 * dp, pos.shape)  # disorder: still exact
    rho = 1000.0 + 300.0 * pos[:, 0] - 500.0 * pos[:, 1]
    mass = rho * dp * dp
    kind = np.full(len(rho), FLUID, dtype=np.int8)
    kern = make_kernel(name, 1.5 * dp)
    grid = make_grid(-0.1, 0.3, -0.1, 0.3, 2 * kern.h)
    cells = cell_of_particles(pos, grid)
    order, start = counting_sort(cells, grid.ncells)
    pos, rho, mass, kind, cells = pos[order], rho[order], mass[order], kind[order], cells[order]
    out = np.empty_like(rho)
    filter_density(pos, rho, mass, kind, cells, start, grid.nx, grid.nz, kern, True, None, out)
    assert np.max(np.abs(out - rho)) < 1e-9 * 1000.0
    shepard = np.empty_like(rho)
    filter_density(pos, rho, mass, kind, cells, start, grid.nx, grid.nz, kern, False, None,
                   shepard)
    assert np.max(np.abs(shepard - rho)) > 1e-3  # Shepard is not exact: the test can fail


def _step(pos, vel, rho, kind, rates, dt, midpoint, work):
    """One step of the solver's stepper (solver.Solver.step without the particle system)."""
    xsph = np.zeros_like(pos)
    acc, drho = rates(pos, vel, rho)
    predictor(pos, vel, rho, kind, acc, drho, xsph, dt, -1e9, *work)
    acc, drho = rates(pos, vel, rho)
    corrector(pos, vel, rho, kind, acc, drho, xsph, dt, -1e9, *work, midpoint)
    if not midpoint:
        close_density(rho, kind, rates(pos, vel, rho)[1], dt, -1e9)


def _oscillator_error(dt: float, midpoint: bool, t_end: float = 2.0,
                      omega: float = 3.0) -> float:
    """Stepper on x'' = -omega^2 x, rho' = -x (both exact solutions known)."""
    pos, vel, rho = np.array([[1.0, 0.0]]), np.zeros((1, 2)), np.array([0.0])
    kind = np.array([FLUID], dtype=np.int8)
    work = (np.empty((1, 2)), np.empty(1))
    def rates(pos, vel, rho):
        return -omega**2 * pos, -pos[:, 0].copy()
    for _ in range(round(t_end / dt)):
        _step(pos, vel, rho, kind, rates, dt, midpoint, work)
    x_exact = math.cos(omega * t_end)
    rho_exact = -math.sin(omega * t_end) / omega
    return max(abs(pos[0, 0] - x_exact), abs(rho[0] - rho_exact))


@pytest.mark.parametrize("midpoint", [False, True])
def test_symplectic_stepper_is_second_order(midpoint):
    errors = [_oscillator_error(dt, midpoint) for dt in (0.02, 0.01, 0.005)]
    orders = [math.log2(errors[i] / errors[i + 1]) for i in range(2)]
    assert orders == pytest.approx([2.0, 2.0], abs=0.15)


def _sound_wave_amplitude(midpoint: bool, w_dt: float = 0.5, steps: int = 2000) -> float:
    """A sound wave's two variables, rho' = -w u, u' = w rho (the acceleration from the
    density, the density rate from the velocity, as in the SPH continuity and momentum
    equations): its amplitude sqrt(rho^2 + u^2) after `steps` steps, from 1."""
    pos, vel, rho = np.zeros((1, 2)), np.zeros((1, 2)), np.array([1.0])
    kind = np.array([FLUID], dtype=np.int8)
    work = (np.empty((1, 2)), np.empty(1))
    def rates(pos, vel, rho):
        return np.array([[rho[0], 0.0]]), -vel[:, 0].copy()
    for _ in range(steps):
        _step(pos, vel, rho, kind, rates, w_dt, midpoint, work)
    return math.hypot(rho[0], vel[0, 0])


def test_seed_density_update_lets_a_sound_wave_grow_and_verlet_does_not():
    """The seed's update (D at n+1/2 from the predicted velocity) is explicit midpoint on
    (rho, u): |G|^2 = 1 + (w dt)^4 / 4, so the amplitude grows by (1 + 1/64)^1000 = 5.3e6
    over 2000 steps at w dt = 0.5. Stormer-Verlet keeps |G| = 1 for w dt < 2: it conserves
    rho^2 (1 - (w dt / 2)^2) + u^2 (half-steps of rho around a kick of u), so the amplitude
    stays within [1, 1 / sqrt(1 - (w dt / 2)^2)] = [1, 1.0328] of where it started."""
    assert _sound_wave_amplitude(True) == pytest.approx((1 + 0.5**4 / 4) ** 1000, rel=1e-6)
    bound = 1 / math.sqrt(1 - 0.25**2)
    assert all(1 - 1e-12 < _sound_wave_amplitude(False, steps=n) < bound + 1e-12
               for n in (1, 3, 1000, 2000))


def test_boundary_density_is_clamped_at_rho0():
    pos, vel, xsph = np.zeros((1, 2)), np.zeros((1, 2)), np.zeros((1, 2))
    rho = np.array([1000.0])
    kind = np.array([FIXED], dtype=np.int8)
    vel_n, rho_n = np.empty((1, 2)), np.empty(1)
    predictor(pos, vel, rho, kind, np.zeros((1, 2)), np.array([-50.0]), xsph, 0.1, 1000.0,
              vel_n, rho_n)
    assert rho[0] == 1000.0 and np.all(pos == 0.0)


def test_time_step_rule_is_honoured(tmp_path):
    """Every step is at most the Monaghan-Kos dt of the state it starts from, and output
    times are landed on exactly."""
    scene = scene_from_dict({"domain": {"length": 1.0}, "resolution": {"dp": 0.04},
                             "wavemaker": {"height": 0.03}, "time": {"end": 0.3},
                             "gauges": {"x": [0.5], "interval": 0.0123},
                             "output": {"interval": 0.1, "vtu": False}})
    sim = make_simulation(scene, tmp_path, progress=False)
    s = sim.solver
    taken, allowed = [], []
    step = s.step

    def checked_step(dt=None):
        allowed.append(s.stable_dt())
        taken.append(step(dt))

    s.step = checked_step
    sim.run()
    taken, allowed = np.array(taken), np.array(allowed)
    assert np.all(taken <= allowed * (1 + 1e-12))
    assert np.median(taken / allowed) == pytest.approx(1.0)  # not needlessly small
    h = s.kernel.h
    assert allowed.max() <= scene.time.cfl * h / s.eos.c0 * (1 + 1e-12)
    t = sim.callbacks["gauges"].series.column("gauges", "time")
    assert t == pytest.approx(0.0123 * np.arange(len(t)), abs=1e-12)
