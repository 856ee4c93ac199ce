"""The sloping bed (boundaries/beach.py): its scene key, its particles, still water on a 1:20
slope, and the run-up probe."""

import math

import h5py
import numpy as np
import pytest
from conftest import SpeedLog

from sphwave.boundaries import SlopingBed
from sphwave.build import build_geometry
from sphwave.particles import FIXED, FLUID
from sphwave.run import make_simulation
from sphwave.scene import SceneError, scene_from_dict
from sphwave.schedules import TimeInterval

DP, DEPTH = 0.01, 0.1
# a 1:20 slope from x = 0.2 m to the end wall at 2.6 m (z = 0.12 m): the still-water
# shoreline at x = 2.2 m, 0.4 m short of the wall
PROFILE = [[0.0, 0.0], [0.2, 0.0], [2.6, 0.12]]


# Monaghan's artificial viscosity (alpha = 0.01) with the laminar, as DualSPHysics runs
# still water and as cases/solitary_beach.toml does: with the laminar alone the shallow
# water over the slope (2-4 spacings deep) carries 1.2-1.5 % of sqrt(g d) by 2-5 s at
# 10 ppd (0.9 % in the same tank with a flat bed), 0.4-0.8 % with it (2026-12-16).
# (The beach case also names Monaghan's wall force, physics.wall_repulsion; with it this
# tank reads 1.49 % of sqrt(g d): not yet below the bar, docs/notebook.md.)
PHYSICS = {"viscosity": "laminar+artificial"}


def beach(**sections):
    data = {"name": "beach", "domain": {"length": 2.6, "height": 0.15, "depth": DEPTH},
            "resolution": {"dp": DP}, "bed": {"profile": PROFILE}, "wavemaker": {"kind": "none"},
            "physics": PHYSICS, "output": {"interval": 1.0, "vtu": False}}
    data.update(sections)
    return scene_from_dict(data)


@pytest.mark.parametrize("profile, words", [
    ([[0.0, 0.0], [0.2, 0.0], [0.1, 0.05], [2.6, 0.1]], "x must increase"),
    ([[0.1, 0.0], [0.2, 0.0], [2.6, 0.1]], "must start at the piston's foot"),
    ([[0.0, 0.0], [0.2, 0.0], [2.5, 0.1]], "must end at the end wall"),
    ([[0.0, 0.0], [0.2, 0.0], [2.6, 0.2]], "< domain.height"),
    ([[0.0, 0.0], [0.01, 0.0], [2.6, 0.1]], "first segment must be flat"),
    ([[0.0, 0.0], [2.6]], "an [x, z] pair"),
    ([[0.0, 0.0]], "at least two"),
])
def test_bad_profiles_are_refused_naming_the_key(profile, words):
    with pytest.raises(SceneError, match="bed.profile") as err:
        beach(bed={"profile": profile})
    assert words in str(err.value)


def test_a_plate_with_a_sloping_bed_is_refused():
    with pytest.raises(SceneError, match="not supported"):
        beach(plate={"position": "B", "start": 1.0, "length": 0.2})


def test_the_staircase_lies_under_the_slope_and_the_fluid_over_it():
    """Every fluid particle is at or above the profile, every bed particle below it and
    within the walls' ceil(2h/dp) layers; each bed particle's ghost node is its mirror image
    through the profile, so it lies above the profile by as much as the particle lies
    below."""
    particles, flume, _ = build_geometry(beach())
    pos, kind = particles.pos, particles.kind
    ground = flume.bed.height(pos[:, 0])
    fluid = kind == FLUID
    assert (pos[fluid, 1] >= ground[fluid]).all()
    assert fluid.sum() > 1000
    bed = (kind == FIXED) & (pos[:, 0] < flume.length)
    below = ground[bed] - pos[bed, 1]
    assert (below > 0).all() and (below < flume.layers * DP).all()
    # the first fluid row over the slope sits within one spacing of the surface
    over = fluid & (pos[:, 0] > 0.2) & (pos[:, 1] < DEPTH - DP)
    first = [(pos[over & np.isclose(pos[:, 0], x), 1] - flume.bed.height(x)).min()
             for x in np.unique(pos[over, 0])[::10]]
    assert max(first) < DP + 1e-12
    ghost = pos[bed] + particles.mirror[bed]
    assert (ghost[:, 1] >= flume.bed.height(ghost[:, 0]) - 1e-12).all()


@pytest.fixture(scope="module")
def still_beach(tmp_path_factory):
    """Still water on the 1:20 slope, 5 s after 1 s of settling."""
    out = tmp_path_factory.mktemp("beach")
    sim = make_simulation(beach(time={"end": 5.0, "settle": 1.0}), out, progress=False)
    mass0 = math.fsum(sim.solver.particles.mass[sim.solver.particles.kind == FLUID])
    speeds = []
    sim.callbacks["speed"] = SpeedLog(speeds, TimeInterval(0.01))
    sim.run()
    return sim, out, mass0, np.array(speeds)


def test_still_water_does_not_slide_down_the_slope(still_beach):
    """The largest fluid speed stays below 1 % of sqrt(g d) over the 5 s (the issue's bar)."""
    _, _, _, speeds = still_beach
    assert speeds[:, 1].max() < 0.01 * math.sqrt(9.81 * DEPTH)


def test_no_leak_at_the_toe_or_the_shoreline(still_beach):
    """No fluid centre behind the slope (the deepest penetration, in /diagnostics, stays
    below a quarter of a spacing) and no fluid lost."""
    sim, out, mass0, _ = still_beach
    with h5py.File(out / "timeseries.h5") as f:
        deepest = f["diagnostics/max_penetration"][:]
    assert deepest.max() < 0.25 * DP
    p = sim.solver.particles
    assert math.fsum(p.mass[p.kind == FLUID]) == mass0


def test_runup_probe_finds_the_still_shoreline(still_beach):
    """In still water the water's edge stays at the still level: the sloping bed's /runup
    within half a spacing of it (the top row's particles start dp/2 under the surface, and
    the level is the top of the highest touching particle's cell: runup.py), and where the
    slope reaches it within 20 spacings of the still shoreline (1:20: ten times that)."""
    _, out, _, _ = still_beach
    with h5py.File(out / "timeseries.h5") as f:
        bed = [n.decode() for n in f["runup/faces"][:]].index("sloping bed")
        runup, x = f["runup/runup"][:, bed], f["runup/x"][:, bed]
    assert len(runup) > 100
    assert np.abs(runup).max() < 0.5 * DP
    assert np.abs(x - (0.2 + 20.0 * DEPTH)).max() < 20.0 * DP


def test_depth_inside_the_staircase_is_the_shorter_way_out():
    """Hand-placed points on the 1:19.85 beach of cases/solitary_beach.toml at 20 ppd, round
    the stair at x = 7.08 m: the column 7.07-7.08 m has its top at 0.15 m, the next one
    (7.08-7.09 m) at 0.16 m."""
    profile = np.array([[0.0, 0.0], [4.0, 0.0], [10.0, 6.0 / 19.85]])
    bed = SlopingBed(profile, 0.01)
    points = {(7.075, 0.149): 0.001,  # on the lower stair, below its top
              (7.075, 0.1501): 0.0,  # resting on it, under the profile (0.1549 m)
              (7.0801, 0.1533): 0.0001,  # at the riser: a tenth of a millimetre in
              (7.0849, 0.1533): 0.0049,  # nearer the riser than the top (6.7 mm up)
              (7.085, 0.158): 0.002}  # over the riser's height: up to the top, 0.16 m
    depth = bed.penetration(np.array(list(points)))
    np.testing.assert_allclose(depth, list(points.values()), rtol=0, atol=1e-12)
