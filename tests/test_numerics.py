"""Numerics that pin the method: MLS exactness, symplectic order, the time-step rule."""

import math
from pathlib import Path

import numpy as np
import pytest

from sphwave.build import build_solver
from sphwave.integrate import predictor, stable_dt
from sphwave.kernels import make_kernel
from sphwave.neighbors import Neighbours, cell_of_particles, counting_sort, make_grid
from sphwave.particles import FIXED, FLUID, kind_mask
from sphwave.physics.filters import filter_density
from sphwave.run import make_simulation
from sphwave.scene import load_scene, scene_from_dict
from sphwave.scheme import DensityFloor

CASES = Path(__file__).parents[1] / "cases"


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
    nbrs = Neighbours(cells, start, grid.nx, grid.nz)
    filter_density(pos, rho, mass, kind, nbrs, kern, True, None, out)
    assert np.max(np.abs(out - rho)) < 1e-9 * 1000.0
    shepard = np.empty_like(rho)
    filter_density(pos, rho, mass, kind, nbrs, kern, False, None, shepard)
    assert np.max(np.abs(shepard - rho)) > 1e-3  # Shepard is not exact: the test can fail


def _oscillator_solver(rates):
    """A real Solver (a 0.2 m tank, no filter, no piston) whose pair loop is replaced by
    `rates(solver) -> (acc, drho)` over its fluid: `Solver.step` itself - the predictor, the
    rates at n + 1/2, the corrector, the re-sort, the end-of-step rates reused by the next
    step and the Verlet density close - is what advances it."""
    scene = scene_from_dict({"domain": {"length": 0.2, "depth": 0.08, "height": 0.12},
                             "resolution": {"dp": 0.02}, "wavemaker": {"kind": "none"},
                             "physics": {"density_filter": "none", "boundary": "dbc",
                                         "xsph": 0.0},
                             "time": {"density_update": "verlet"}})
    s = build_solver(scene)

    def substitute(visc_rate: bool = True):
        fluid = s.particles.kind == FLUID
        acc, drho = rates(s)
        s.acc[:] = 0.0
        s.drho[:] = 0.0
        s.acc[fluid], s.drho[fluid] = acc[fluid], drho[fluid]

    s.rates = substitute
    s.rates()
    return s


def _oscillator_error(dt: float, midpoint: bool, t_end: float = 2.0,
                      omega: float = 3.0) -> float:
    """Each fluid particle on x'' = -omega^2 (x - x0), rho' = -(x - x0) (exact solutions
    known), started at x - x0 = 1, rho = 0; the largest error at t_end."""
    def rates(s):
        off = s.particles.pos - s.particles.pos0
        return -omega**2 * off * np.array([1.0, 0.0]), -off[:, 0]

    s = _oscillator_solver(rates)
    s.density_update = "midpoint" if midpoint else "verlet"
    p = s.particles
    f = p.kind == FLUID
    p.pos[f, 0] = p.pos0[f, 0] + 1.0
    p.rho[f] = 0.0
    s.rates()
    for _ in range(round(t_end / dt)):
        s.step(dt)
    f = p.kind == FLUID
    x_err = np.abs(p.pos[f, 0] - p.pos0[f, 0] - math.cos(omega * t_end)).max()
    rho_err = np.abs(p.rho[f] + math.sin(omega * t_end) / omega).max()
    return max(x_err, rho_err)


@pytest.mark.parametrize("midpoint", [False, True])
def test_symplectic_stepper_is_second_order(midpoint):
    errors = [_oscillator_error(dt, midpoint) for dt in (0.02, 0.01, 0.005)]
    orders = [math.log2(errors[i] / errors[i + 1]) for i in range(2)]
    assert orders == pytest.approx([2.0, 2.0], abs=0.15)


def _sound_wave_amplitude(midpoint: bool, w_dt: float = 0.5, steps: int = 2000) -> float:
    """A sound wave's two variables, rho' = -w u, u' = w rho (the acceleration from the
    density, the density rate from the velocity, as in the SPH continuity and momentum
    equations), with w = 1 and dt = w_dt, stepped by `Solver.step`: the largest amplitude
    sqrt(rho^2 + u^2) over the fluid after `steps` steps, from 1."""
    def rates(s):
        p = s.particles
        acc = np.zeros_like(p.pos)
        acc[:, 0] = p.rho
        return acc, -p.vel[:, 0].copy()

    s = _oscillator_solver(rates)
    s.density_update = "midpoint" if midpoint else "verlet"
    p = s.particles
    p.rho[p.kind == FLUID] = 1.0
    s.rates()
    for _ in range(steps):
        s.step(w_dt)
    f = p.kind == FLUID
    return float(np.hypot(p.rho[f], p.vel[f, 0]).max())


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


def _dam_break_state(dt: float, t_end: float, overrides: list[str]) -> np.ndarray:
    """The real SPH rates and step on a coarse dam break (walls, fixed dt): each fluid
    particle's (x, z, u, w, rho) at t_end, in particle-id order."""
    scene = load_scene(CASES / "dam_break.toml", ["resolution.dp=0.0146", *overrides])
    s = build_solver(scene)
    for _ in range(round(t_end / dt)):
        s.step(dt)
    p = s.particles
    f = p.kind == FLUID
    return np.column_stack([p.pos[f], p.vel[f], p.rho[f]])[np.argsort(p.pid[f])]


DELTA_SPH_VERLET = pytest.mark.xfail(strict=True, reason=(
    "first order: the Verlet close rho^{n+1} = rho^{n+1/2} + dt/2 D^{n+1} takes D from the "
    "end-of-step rates, evaluated at rho^{n+1/2}; the continuity part does not depend on rho, "
    "the delta-SPH diffusion does, so its lag costs O(dt^2) a step (measured order 1.0-1.2; "
    "docs/notebook.md, 2026-12-16)"))


@pytest.mark.parametrize("overrides", [
    pytest.param(["physics.viscosity=laminar", "physics.density_diffusion=none",
                  "physics.xsph=0.5"], id="laminar+xsph"),
    pytest.param(["physics.density_diffusion=none"], id="artificial"),
    pytest.param(["time.density_update=midpoint"], id="artificial+delta-midpoint"),
    pytest.param([], id="artificial+delta-verlet", marks=DELTA_SPH_VERLET),
])
def test_real_step_converges_at_second_order_in_time(overrides):
    """The solver's own step on the full SPH rates (the dam break at a/10: walls, their
    clamp, the free surface): halving dt twice at a fixed end time (40 steps of 1e-4 s; the
    stable dt is 1.7e-4 s) shrinks the change of every variable by 4 each time. Measured
    orders 1.90-2.04; the bar is 2 +- 0.15. (A per-pair switch, artificial viscosity's
    v.r < 0, is crossed a fixed number of times whatever dt, so it keeps the order.)"""
    dt0 = 1.0e-4
    states = [_dam_break_state(dt0 / k, 40 * dt0, overrides) for k in (1, 2, 4)]
    coarse = np.abs(states[0] - states[1]).max(axis=0)
    fine = np.abs(states[1] - states[2]).max(axis=0)
    assert np.log2(coarse / fine) == pytest.approx(np.full(5, 2.0), abs=0.15)


def test_boundary_density_is_clamped_at_rho0():
    pos, vel, xsph = np.zeros((1, 2)), np.zeros((1, 2)), np.zeros((1, 2))
    rho = np.array([1000.0])
    kind = np.array([FIXED], dtype=np.int8)
    pos_n, vel_n, rho_n = np.empty((1, 2)), np.empty((1, 2)), np.empty(1)
    walls = DensityFloor(rho0=1000.0, clamped=kind_mask(FIXED))
    predictor(pos, vel, rho, kind, np.zeros((1, 2)), np.array([-50.0]), xsph, 0.1, walls,
              pos_n, vel_n, rho_n)
    assert rho[0] == 1000.0 and np.all(pos == 0.0)


@pytest.mark.parametrize("slowest", [0, 137, 1999])
def test_the_time_step_is_monaghan_and_kos_over_every_particle(slowest):
    """stable_dt against the rule written out in NumPy, cfl min(min_fluid sqrt(h / |a|),
    min_all h / (c0 + s)), on random states whose smallest limit sits at the first, a middle
    and the last particle (a reduction that skips a thread's share misses one of them).
    Walls' accelerations and fluid at rest set no force limit. A minimum is exact, so the
    two must agree to the bit."""
    rng = np.random.default_rng(slowest)
    n, h, c0, cfl = 2000, 0.013, 14.0, 0.2
    kind = np.where(rng.random(n) < 0.3, FIXED, FLUID).astype(np.int32)
    acc = rng.normal(0.0, 5.0, (n, 2))
    visc = rng.random(n) * 2.0
    acc[3] = 0.0  # at rest: no force limit
    kind[slowest] = FLUID
    acc[slowest] = (900.0, -400.0)  # the largest force: the smallest limit
    acc[np.flatnonzero(kind == FIXED)[:5]] = 1e9  # a wall's "force" is not a limit
    fluid = (kind == FLUID) & (np.hypot(*acc.T) > 0.0)
    force = np.sqrt(h / np.hypot(*acc[fluid].T)).min()
    sound = (h / (c0 + visc)).min()
    assert stable_dt(acc, visc, kind, h, c0, cfl) == cfl * min(force, sound)
    visc[n - 1 - slowest] = 1e6  # now the viscous rate of another particle decides
    assert stable_dt(acc, visc, kind, h, c0, cfl) == cfl * (h / (c0 + 1e6))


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
