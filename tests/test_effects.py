"""Effects the scene does not name are None in the solver, so their code is compiled out."""

import numpy as np
import pytest

from sphwave.build import build_solver, scheme_from_scene
from sphwave.particles import FIXED, MOVING, PLATE_TOP
from sphwave.physics.boundary import ModifiedDBC
from sphwave.physics.filters import MLSFilter, ShepardFilter
from sphwave.physics.viscosity import LaminarViscosity, MonaghanArtificialViscosity
from sphwave.scene import scene_from_dict


def _effects(**physics):
    scene = scene_from_dict({"physics": physics})
    return scheme_from_scene(scene, 0.026, 14.0)


def test_none_means_absent():
    e = _effects(viscosity="none", density_filter="none", xsph=0.0, density_diffusion="none",
                 boundary="dbc")
    assert all(v is None for v in e._replace(gravity=None))


def test_named_effects_are_built():
    e = _effects(viscosity="laminar+artificial", density_filter="shepard", xsph=0.5,
                 density_diffusion="molteni")
    assert isinstance(e.laminar, LaminarViscosity) and e.laminar.nu == 1e-6
    assert isinstance(e.artificial, MonaghanArtificialViscosity)
    assert isinstance(e.density_filter, ShepardFilter) and e.density_filter.every == 30
    assert e.xsph.eps == 0.5 and e.diffusion.delta == 0.1
    assert isinstance(_effects().density_filter, MLSFilter)
    assert isinstance(_effects().walls, ModifiedDBC) and _effects().walls.every == 30


def test_plate_visibility_only_with_a_plate():
    no_plate = build_solver(scene_from_dict({"domain": {"length": 1.0},
                                             "resolution": {"dp": 0.04}}))
    assert no_plate.solids.plate is None


def _diffusion_rate(kind):
    """The density rate that delta-SPH adds to still water on its hydrostatic lattice."""
    def drho(diffusion):
        s = build_solver(scene_from_dict({"domain": {"length": 0.6}, "resolution": {"dp": 0.02},
                                          "physics": {"density_diffusion": diffusion}}))
        f = s.particles.kind == 0
        return s.drho[f], s.particles.pos[f, 1]
    base, z = drho("none")
    return np.abs(drho(kind)[0] - base), z


def test_fourtakas_leaves_hydrostatic_water_alone():
    """Molteni-Colagrossi diffuses the hydrostatic density gradient where the kernel is cut (the
    bed and the surface rows); the hydrostatic correction removes it. What is left is the
    lattice's start, p = rho0 g (h - z), against the balance dp/dz = -rho g the correction
    assumes: their slopes differ by rho/rho0 - 1 <= 1 % (at the bed), so the bar is 2 % of the
    uncorrected term (measured: 0.8 %; the linearised correction without the density factor
    left 5.0 %, and a flipped sign would double the term)."""
    molteni, z = _diffusion_rate("molteni")
    fourtakas, _ = _diffusion_rate("fourtakas")
    assert molteni.max() > 0.0
    assert fourtakas.max() < 0.02 * molteni.max()


def _lj_solver(wall_repulsion, drop=0.0, reach=1.0):
    """A 0.4 m tank at dp = 0.02, and the index of the bottom-row fluid particle at x = 0.21 m,
    moved `drop` down towards the bed's first row (dp below it on the lattice); the force's
    range is `reach` spacings (physics.repulsion_range)."""
    s = build_solver(scene_from_dict({"domain": {"length": 0.4}, "resolution": {"dp": 0.02},
                                      "physics": {"wall_repulsion": wall_repulsion,
                                                  "repulsion_range": reach}}))
    p = s.particles

    def at(z):
        return np.flatnonzero((p.kind == 0) & np.isclose(p.pos[:, 0], 0.21)
                              & np.isclose(p.pos[:, 1], z))[0]

    if drop:
        p.pos[at(0.01), 1] -= drop
        s.sort()
        s.rates()
    return s, at(0.01 - drop)


def test_wall_repulsion_is_named_by_the_scene():
    """Absent by default in a tank with no plate and a piston that stands still; named, it
    comes from the bed, the end wall and the piston. A moving piston repels by default
    (`physics.piston_repulsion`), and only it."""
    assert _lj_solver("none")[0].scheme.repulsion is None
    rep = _lj_solver("lennard_jones")[0].scheme.repulsion
    assert rep.kinds == (1 << FIXED) | (1 << MOVING) and not rep.kinds & (1 << PLATE_TOP)
    tank = {"domain": {"length": 0.4}, "resolution": {"dp": 0.02}, "wavemaker": {}}
    assert build_solver(scene_from_dict(tank)).scheme.repulsion.kinds == 1 << MOVING
    off = build_solver(scene_from_dict({**tank, "physics": {"piston_repulsion": "none"}}))
    assert off.scheme.repulsion is None


def test_wall_repulsion_acts_only_closer_than_dp():
    """On the starting lattice every fluid particle is at least dp from a wall particle, so
    the rates are those without it up to round-off; a particle moved to half a spacing above
    the bed's first row is pushed up by Monaghan's force, D [(r0/r)^12 - (r0/r)^4] / r =
    9.81 (4096 - 16) / 0.01 = 4.0e6 m/s^2 from the particle under it alone."""
    off, _ = _lj_solver("none")
    on, _ = _lj_solver("lennard_jones")
    # Not bit for bit: with the force compiled in, LLVM may vectorise the loop's sums in
    # another order (measured: up to 2.8e-14 m/s^2 apart, sums of ~50 terms of up to ~10
    # m/s^2). The force, were it to act beyond dp, would give tens of m/s^2 (D [2^-6 - 2^-2]
    # / (sqrt 2 dp) = -32 m/s^2 from a diagonal neighbour), eleven orders above this bound.
    np.testing.assert_allclose(off.acc, on.acc, rtol=0.0, atol=1e-12)
    off, a = _lj_solver("none", drop=0.01)
    on, b = _lj_solver("lennard_jones", drop=0.01)
    push = on.acc[b, 1] - off.acc[a, 1]
    # one pair (the bed's diagonal neighbours are 1.1 dp away): equal up to rounding
    assert push == pytest.approx(9.81 * (2.0**12 - 2.0**4) / 0.01, rel=1e-9)


def test_a_shorter_range_acts_only_closer_than_it():
    """With physics.repulsion_range = 0.75 (r0 = 0.015 m) a particle 0.8 dp above the bed's
    first row (0.016 m, moved 0.004 m down) feels nothing, and one at 0.5 dp is pushed up by
    D [(r0/r)^12 - (r0/r)^4] / r = 9.81 (1.5^12 - 1.5^4) / 0.01 = 1.22e5 m/s^2, the pair
    under it alone (its diagonal bed neighbours are 1.1 dp away)."""
    for drop, expected in ((0.004, 0.0), (0.01, 9.81 * (1.5**12 - 1.5**4) / 0.01)):
        off, a = _lj_solver("none", drop)
        on, b = _lj_solver("lennard_jones", drop, reach=0.75)
        # the sums of ~50 terms of up to ~10 m/s^2 differ by round-off when the force is
        # compiled in (the test above); a force acting at 0.8 dp would give at least
        # D [(0.75 / 0.8)^12 - (0.75 / 0.8)^4] / 0.016 = -191 m/s^2
        assert on.acc[b, 1] - off.acc[a, 1] == pytest.approx(expected, rel=1e-9, abs=1e-9)


def _pushed_up(piston_repulsion: str, x: float) -> float:
    """The upward acceleration Monaghan's force adds to the bottom-row fluid particle nearest
    x (m) when it is moved half a spacing down towards the bed's first row, in a 1 m tank at
    dp = 0.02 whose Goring piston (stroke 0.16 m) moves: the rates with `piston_repulsion`
    less those with "none"."""
    def rate(rep):
        s = build_solver(scene_from_dict({"domain": {"length": 1.0}, "resolution": {"dp": 0.02},
                                          "wavemaker": {},
                                          "physics": {"piston_repulsion": rep}}))
        p = s.particles
        bottom = np.flatnonzero((p.kind == 0) & np.isclose(p.pos[:, 1], 0.01))
        i = bottom[np.argmin(np.abs(p.pos[bottom, 0] - x))]
        pid = p.pid[i]
        p.pos[i, 1] -= 0.01
        s.sort()
        s.rates()
        return s.acc[np.flatnonzero(s.particles.pid == pid)[0], 1]

    return rate(piston_repulsion) - rate("none")


def test_the_piston_foot_repels_only_when_named():
    """With "lennard_jones+foot" the bed within a kernel support (2h = 0.052 m here) of the
    piston's stroke pushes a fluid particle half a spacing above its first row up, by the one
    pair under it, D [(r0/r)^12 - (r0/r)^4] / r = 9.81 (4096 - 16) / 0.01 m/s^2 (as for the
    whole bed above); at x = 0.5 m, past the foot, nothing; and with the default
    "lennard_jones" (the piston only) not at the foot either. Fails if the foot's bound is
    dropped (the whole bed repels) or the flag never reaches the pack."""
    one_pair = 9.81 * (2.0**12 - 2.0**4) / 0.01
    assert _pushed_up("lennard_jones+foot", 0.11) == pytest.approx(one_pair, rel=1e-9)
    assert abs(_pushed_up("lennard_jones+foot", 0.5)) < 1e-9
    assert abs(_pushed_up("lennard_jones", 0.11)) < 1e-9


@pytest.mark.parametrize("wall_surface, calls, mirrored", [("ghost", 40, 0),
                                                            ("continuity", 0, 0),
                                                            ("mirror", 40, 82)])
def test_the_walls_surface_pass_runs_only_when_named(monkeypatch, wall_surface, calls,
                                                     mirrored):
    """physics.wall_surface = "ghost" runs the walls' per-step surface pass
    (physics/boundary.py) at every step; "continuity" (the default) never calls it;
    "mirror" runs it and, at every evaluation of the pair loop, the mirror images' pass,
    which the others never call: once at the start, twice a step and once more after the
    density filter and the walls' reset at step 30 (1 + 80 + 1)."""
    from sphwave import solver as solver_module

    count, mirror_count = [], []
    real, real_mirror = solver_module.surface_density, solver_module.mirror_walls
    monkeypatch.setattr(solver_module, "surface_density",
                        lambda *a: (count.append(1), real(*a))[1])
    monkeypatch.setattr(solver_module, "mirror_walls",
                        lambda *a: (mirror_count.append(1), real_mirror(*a))[1])
    s = build_solver(scene_from_dict({"domain": {"length": 0.6}, "resolution": {"dp": 0.04},
                                      "physics": {"wall_surface": wall_surface}}))
    for _ in range(40):
        s.step()
    assert len(count) == calls
    assert len(mirror_count) == mirrored
