"""Wave trains in the solver: the harmonic paddle that moves behind x = 0, the damping zone
that only a scene naming it pays for, and the scene's refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import h5_datasets, wavenumber_by_bisection

from sphwave.build import build_solver
from sphwave.particles import FIXED, FLUID, MOVING
from sphwave.physics.damping import DampingZone, damp_velocities
from sphwave.scene import SceneError, scene_from_dict

TANK = {"domain": {"length": 2.0, "depth": 0.2, "height": 0.3}, "resolution": {"dp": 0.02}}
REGULAR = {"kind": "regular", "height": 0.02, "period": 1.0, "ramp": 0.5}


def _solver(**sections):
    return build_solver(scene_from_dict({**TANK, **sections}))


def test_the_bed_runs_on_behind_a_piston_that_moves_back():
    s = _solver(wavemaker=REGULAR)
    p, back = s.particles, s.piston.motion.back
    bed = (p.kind == FIXED) & (p.pos[:, 1] < 0.0)
    # a kernel support (2h = 4 dp with coefh 2? here the default coefh) beyond its furthest
    assert p.pos[bed, 0].min() < -back - 2.0 * s.kernel.h + 0.5 * 0.02
    assert p.pos[p.kind == MOVING, 1].min() > 0.0  # the bed fills the corner, not the piston
    gaps = np.hypot(*(p.pos[:, None, :] - p.pos[None, :, :]).transpose(2, 0, 1))
    np.fill_diagonal(gaps, np.inf)
    assert gaps.min() > 0.99 * 0.02  # no solid particle on top of another


def test_the_water_follows_the_piston_behind_its_rest_position():
    """Over a period the paddle goes S/2 behind x = 0 (S = H / m1); the water follows it
    with no particle escaping into a solid and no mass lost."""
    s = _solver(wavemaker=REGULAR)
    mass = s.particles.mass[s.particles.kind == FLUID].sum()
    xs, behind = [], []
    while s.t < 1.0:
        s.step()
        f = s.particles.kind == FLUID
        xs.append(s.piston_x())
        behind.append(s.particles.pos[f, 0].min())
        assert not s.flume.escaped(s.particles.pos[f], s.piston_x()).any()
    back, dp = s.piston.motion.back, 0.02
    assert min(xs) < -0.8 * back
    # the first column, dp/2 in front of the face at rest, went back with it and left no gap
    assert min(behind) < 0.5 * dp - 0.7 * back
    assert max(b - x for b, x in zip(behind, xs, strict=True)) < dp
    assert s.particles.mass[s.particles.kind == FLUID].sum() == mass


def test_damp_velocities_against_its_formula():
    rng = np.random.default_rng(0)
    pos = np.column_stack([rng.uniform(0.0, 2.0, 200), rng.uniform(0.0, 0.2, 200)])
    vel = rng.normal(size=(200, 2))
    kind = np.where(rng.uniform(size=200) < 0.9, FLUID, FIXED).astype(np.int8)
    zone, dt = DampingZone(1.2, 1.8, 10.0), 1e-3
    expected = vel.copy()
    for i in range(200):
        if kind[i] == FLUID and pos[i, 0] > 1.2:
            s = min((pos[i, 0] - 1.2) / 0.6, 1.0)
            expected[i] *= math.exp(-10.0 * s * s * dt)
    damp_velocities(pos, vel, kind, zone, dt)
    np.testing.assert_allclose(vel, expected, rtol=1e-15)


@pytest.mark.parametrize("named, calls", [(True, 30), (False, 0)])
def test_the_damping_zone_runs_only_when_named(monkeypatch, named, calls):
    from sphwave import solver as solver_module

    count = []
    real = solver_module.damp_velocities
    monkeypatch.setattr(solver_module, "damp_velocities",
                        lambda *a: (count.append(1), real(*a))[1])
    zone = {"damping": {"start": 1.0}} if named else {}
    s = _solver(wavemaker=REGULAR, **zone)
    assert (s.damping is not None) == named
    for _ in range(30):
        s.step()
    assert len(count) == calls
    if named:
        assert s.damping == DampingZone(1.0, 2.0, 10.0)  # end 0: the end wall


def test_waves_die_in_the_damping_zone():
    """A wave train into a zone over the last metre: after 3 s the fluid's kinetic energy
    beyond 1.6 m is a small part of that before the zone (without the zone the wave goes
    on to the wall and back)."""
    def energy_split(**zone):
        s = _solver(wavemaker=REGULAR, **zone)
        while s.t < 3.0:
            s.step()
        p = s.particles
        f = p.kind == FLUID
        ke = 0.5 * p.mass[f] * (p.vel[f] ** 2).sum(axis=1)
        x = p.pos[f, 0]
        return ke[x > 1.6].sum() / ke[(x > 0.4) & (x < 1.0)].sum()

    damped, open_end = energy_split(damping={"start": 1.0}), energy_split()
    assert damped < 0.2 * open_end


@pytest.mark.parametrize("sections, key", [
    ({"wavemaker": {**REGULAR, "period": 6.0}}, "wavemaker.period"),  # Ursell
    ({"wavemaker": {**REGULAR, "height": 0.15, "period": 0.5}}, "wavemaker.height"),  # breaks
    ({"damping": {"start": 2.5}}, "damping.start"),
    ({"damping": {"start": 1.0, "end": 3.0}}, "damping.end"),
    ({"wavemaker": {"kind": "irregular", "seed": 1.5}}, "wavemaker.seed"),
    ({"wavemaker": {"kind": "irregular", "height": 0.0}}, "wavemaker.height"),
    ({"wavemaker": {"kind": "irregular", "period": 1.0, "duration": 3.0}},
     "wavemaker.duration"),
    ({"wavemaker": {"kind": "focused", "focus_x": 5.0}}, "wavemaker.focus_x"),
])
def test_the_scene_refuses_what_cannot_be_made(sections, key):
    with pytest.raises(SceneError, match=key.replace(".", r"\.")):
        scene_from_dict({**TANK, **sections})


AWAS = {**TANK, "name": "awas", "wavemaker": {**REGULAR, "absorption": "awas"},
        "gauges": {"x": [0.5, 1.0]}, "time": {"end": 0.6}, "output": {"vtu": False}}



def test_the_absorbing_paddle_is_corrected_only_when_named_and_resumes_exactly(tmp_path):
    """`absorption = "awas"` adds the per-step correction (and without it there is none); a
    run stopped half-way and resumed from its checkpoint, in this process, ends with the same
    records as the whole run, the paddle's correction included (its state is restored)."""
    from sphwave.run import make_simulation

    plain = make_simulation(scene_from_dict({**AWAS, "wavemaker": REGULAR}), tmp_path / "p",
                            progress=False)
    assert "absorption" not in plain.callbacks
    scene = scene_from_dict(AWAS)
    whole = make_simulation(scene, tmp_path / "whole", progress=False)
    assert "absorption" in whole.callbacks
    whole.run()
    half = make_simulation(scene, tmp_path / "half", max_steps=400, progress=False)
    half.run()
    assert half.t < 0.6
    again = make_simulation(scene, tmp_path / "half", progress=False, resume=True)
    again.run(resumed=True)
    a, b = (h5_datasets(tmp_path / run / "timeseries.h5") for run in ("whole", "half"))
    assert sorted(a) == sorted(b)
    assert np.abs(a["absorption/du"]).max() > 0.0  # it corrected the paddle
    for name in a:
        assert np.array_equal(a[name], b[name], equal_nan=a[name].dtype.kind == "f"), name


def test_the_absorber_hands_on_the_wave_as_it_reaches_the_face():
    """A wave coming back, eta = A cos(omega t + k x), read at x_r = 0.06 m at uneven steps:
    the delay line gives the paddle the wave at its face, A cos(omega t), to within linear
    interpolation's error (dt^2 omega^2 A / 8 for the largest step); the reading itself
    would lead it by k x_r = 0.2 rad, 0.2 A. Nothing before the first reading's lag.
    (The delay line's own test: the callback reads at 4h and delays by 4h / c.)"""
    from sphwave.callbacks.absorption import ActiveAbsorption

    a, omega, x_r = 0.03, 2.0 * math.pi / 1.26, 0.06
    k = wavenumber_by_bisection(omega, 0.3)
    lag = x_r * k / omega
    line = ActiveAbsorption(None, None, None)
    rng = np.random.default_rng(3)
    t, worst, lead = 0.0, 0.0, 0.0
    steps = rng.uniform(2e-4, 8e-4, 4000)
    for dt in steps:
        t += dt
        got = line._delayed(t, a * math.cos(omega * t + k * x_r), lag)
        if t < lag:
            assert got == 0.0
            continue
        worst = max(worst, abs(got - a * math.cos(omega * t)))
        lead = max(lead, abs(a * math.cos(omega * t + k * x_r) - a * math.cos(omega * t)))
    assert worst <= steps.max() ** 2 * omega**2 * a / 8.0
    assert lead > 0.15 * a  # what the delay takes away
    assert line._t[-1] - line._t[0] <= lag + steps.max()  # no older readings kept
