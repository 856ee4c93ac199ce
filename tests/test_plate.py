"""A thin plate acts as a wall: hydrostatic pressure on both faces, buoyancy, no crossing."""

import math

import h5py
import numpy as np
import pytest

from sphwave.build import build_geometry
from sphwave.particles import FLUID, PLATE_BOTTOM, PLATE_TOP
from sphwave.physics.plate import visible
from sphwave.run import make_simulation
from sphwave.scene import scene_from_dict
from sphwave.schedules import IterationInterval

G, RHO = 9.81, 1000.0


def plate_scene(position, thickness=0.02, wave=False, end=3.0, dp=0.02, **extra):
    """The 3 m tank with a 1 m plate at `position` (None: no plate)."""
    data = {"name": f"plate_{position}", "domain": {"length": 3.0},
            "resolution": {"dp": dp}, "time": {"end": end},
            "gauges": {"x": [0.5, 1.5, 2.5]}, "output": {"interval": 1.0, "vtu": False}}
    if position is not None:
        data["plate"] = {"position": position, "start": 1.0, "length": 1.0,
                         "thickness": thickness}
    if wave:
        data["wavemaker"] = {"height": 0.024}
    data.update(extra)
    return scene_from_dict(data)


class CrossingWatch:
    """Every step, each fluid particle's move from its last position: one that crosses the
    plate's mid-plane within the plate's columns (x0 <= x <= x1, its ends included) went
    through the plate. Going round an end crosses the mid-plane beside it, which is allowed.
    Collects (t, pid, x at the crossing)."""

    def __init__(self, sim) -> None:
        self.schedule = IterationInterval(1)
        self.plate = sim.solver.flume.plate.visibility
        self.last = self._positions(sim)
        self.crossings = []

    @staticmethod
    def _positions(sim) -> np.ndarray:
        p = sim.solver.particles
        f = p.kind == FLUID
        out = np.full((p.n, 2), np.nan)
        out[p.pid[f]] = p.pos[f]
        return out

    def __call__(self, sim) -> None:
        now = self._positions(sim)
        (x0, z0), (x1, z1) = self.last.T, now.T
        zm = self.plate.zm
        crossed = np.flatnonzero((z0 - zm) * (z1 - zm) < 0)
        frac = (zm - z0[crossed]) / (z1[crossed] - z0[crossed])
        xc = x0[crossed] + frac * (x1[crossed] - x0[crossed])
        through = (xc >= self.plate.x0) & (xc <= self.plate.x1)
        self.crossings += [(sim.t, int(i), float(x)) for i, x in
                           zip(crossed[through], xc[through], strict=True)]
        self.last = now


def watch_crossings(sim) -> CrossingWatch | None:
    if sim.solver.flume.plate.on_bed:  # a plate on the bed (A) has no fluid below
        return None
    sim.callbacks["crossings"] = CrossingWatch(sim)
    return sim.callbacks["crossings"]


def inside_plate(sim):
    """Fluid particles whose centre lies behind one of the plate's faces (Plate.penetration;
    the watchdog allows a quarter spacing, this allows none)."""
    p = sim.solver.particles
    return int((sim.solver.flume.plate.penetration(p.pos[p.kind == FLUID]) > 0.0).sum())


@pytest.fixture(scope="module", params=[0.02, 0.01])
def still_b(request, tmp_path_factory):
    """Still water, plate at B; thickness 0.02 (one layer at dp = 0.02) and 0.01 (thinner
    than a particle spacing: the single-layer limit)."""
    sim = make_simulation(plate_scene("B", thickness=request.param),
                          tmp_path_factory.mktemp("still_b"), progress=False)
    watch = watch_crossings(sim)
    sim.run()
    return sim, watch


def test_still_pressures_are_hydrostatic_on_both_faces(still_b):
    sim, _ = still_b
    ser = sim.callbacks["plate"].series
    z_below, z_above = sim.solver.flume.plate.faces
    t = ser.column("plate", "time")
    late = t >= 1.0  # after the initial settling
    depth = sim.solver.flume.depth
    above = ser.column("plate", "pressure_above")[late].mean()
    below = ser.column("plate", "pressure_below")[late].mean()
    assert above == pytest.approx(RHO * G * (depth - z_above), rel=0.02)
    assert below == pytest.approx(RHO * G * (depth - z_below), rel=0.02)


def test_still_force_is_buoyancy(still_b):
    """Net upward force = rho g (effective thickness) L, within 10 % (the issue's band)."""
    sim, _ = still_b
    ser = sim.callbacks["plate"].series
    plate = sim.solver.flume.plate
    late = ser.column("plate", "time") >= 1.0
    force = ser.column("plate", "force_z")[late].mean()
    length = len(plate.columns) * sim.solver.flume.dp
    buoyancy = RHO * G * (plate.faces[1] - plate.faces[0]) * length
    assert force == pytest.approx(buoyancy, rel=0.10)


def test_no_particle_crosses_the_still_plate(still_b):
    sim, watch = still_b
    assert watch.crossings == []
    assert inside_plate(sim) == 0


# A (on the bed: no fluid below, nothing to cross) and B (deepest, its still water checked
# by still_b) in the slow tier; C and D, the plates the crest nearly or fully reaches, here
@pytest.mark.parametrize("position", [pytest.param("A", marks=pytest.mark.slow),
                                      pytest.param("B", marks=pytest.mark.slow), "C", "D"])
def test_wave_over_plate_no_crossing_mass_exact(tmp_path, position):
    """The seed's wave over a 1 m plate at each position, 4 s (the crest crosses it): no
    particle's path goes through the plate at any step, its ends included."""
    scene = plate_scene(position, wave=True, end=4.0)
    sim = make_simulation(scene, tmp_path, progress=False)
    p = sim.solver.particles
    mass0 = math.fsum(p.mass[p.kind == FLUID])
    watch = watch_crossings(sim)
    sim.run()
    p = sim.solver.particles
    assert math.fsum(p.mass[p.kind == FLUID]) == mass0
    assert inside_plate(sim) == 0
    assert watch is None or watch.crossings == []
    assert np.isfinite(p.pos).all()


def still_max_speed(position, tmp_path):
    """Largest fluid speed over 1 s <= t <= 3 s of still water (after the first settling)."""
    sim = make_simulation(plate_scene(position, end=3.0), tmp_path, progress=False)
    sim.run()
    with h5py.File(tmp_path / "timeseries.h5") as f:
        t, vmax = f["diagnostics/time"][:], f["diagnostics/max_speed"][:]
    return vmax[t >= 1.0].max()


@pytest.fixture(scope="module")
def no_plate_noise(tmp_path_factory):
    return still_max_speed(None, tmp_path_factory.mktemp("noplate"))


# B in the slow tier: the quietest (1.02) and the one the still_b tests watch already
@pytest.mark.parametrize("position", [pytest.param("B", marks=pytest.mark.slow), "C", "D"])
def test_still_water_with_plate_is_as_quiet_as_without(tmp_path, position, no_plate_noise):
    """The plate adds no currents of its own. The tank without a plate has particle-scale
    noise of 0.90 % of sqrt(g h) in this window (the lattice relaxing); measured with the
    plate (2026-12-15, one copy of the plate's rows beside its ends): 1.02 (B), 1.05 (C),
    1.80 (D) times that. The earlier end treatment gave 4.6 (D), 6.5 (C) and 21 (B) times
    it, so a bound of 2 times separates the two."""
    assert still_max_speed(position, tmp_path) < 2.0 * no_plate_noise


def test_fluid_beside_an_end_sees_one_copy_of_the_plate_whatever_its_height():
    """Beside an end the fluid sees the plate's own rows of one set only. The row level with
    a one-row plate (10 ppd) sits on the mid-plane; when the copy it saw followed its side
    of the mid-plane, a vibration of 1e-9 m switched it, and the particles at the plate's
    ends burst in 30 s of still water (docs/validation_history.md, Hard cases)."""
    particles, flume, _ = build_geometry(plate_scene("B"))
    thin = flume.plate.visibility
    plate = (particles.kind == PLATE_TOP) | (particles.kind == PLATE_BOTTOM)
    idx = np.flatnonzero(plate)

    def seen(x, z):
        return {i for i in idx if visible(thin, x, z, *particles.pos[i], particles.kind[i])}

    x = thin.x1 + 0.01  # the first fluid column beside the end
    below, above = seen(x, thin.zm - 1e-9), seen(x, thin.zm + 1e-9)
    assert below and below == above
    assert all(particles.kind[i] == PLATE_BOTTOM for i in below)
    over = seen(thin.x1 - 0.01, thin.zm + 0.02)  # over the plate: the top set and its ghosts
    assert over and all(particles.kind[i] == PLATE_TOP for i in over)

