"""Damped settling before t = 0 (time.settle, sphwave/settling.py): what it leaves behind."""

import numpy as np
import pytest
from conftest import SpeedLog

from sphwave.build import build_solver
from sphwave.particles import FLUID, MOVING
from sphwave.run import make_simulation
from sphwave.scene import SceneError, scene_from_dict
from sphwave.schedules import IterationInterval
from sphwave.settling import settle


def _piston_tank(settle_s: float):
    return scene_from_dict({"name": "settle", "domain": {"length": 1.0},
                            "resolution": {"dp": 0.04}, "wavemaker": {"kind": "goring_piston"},
                            "time": {"end": 0.05, "settle": settle_s},
                            "output": {"interval": 1.0, "vtu": False}})


def test_settling_leaves_the_fluid_at_rest_at_t0_with_the_piston_where_it_starts(tmp_path):
    scene = _piston_tank(0.2)
    bare = build_solver(scene)
    sim = make_simulation(scene, tmp_path, progress=False)
    s, p = sim.solver, sim.solver.particles
    assert (s.t, s.steps) == (0.0, 0)
    assert np.all(p.vel[p.kind == FLUID] == 0.0)
    # the piston's particles are where an unsettled run starts them (held while settling)
    moving = np.sort(p.pos[p.kind == MOVING], axis=0)
    assert np.array_equal(moving, np.sort(bare.particles.pos[bare.particles.kind == MOVING],
                                          axis=0))
    assert p.n == bare.particles.n
    assert np.sum(p.mass) == pytest.approx(np.sum(bare.particles.mass), rel=1e-15)
    # the fluid has moved: the lattice relaxed (one spacing is 0.04 m)
    fluid = p.kind == FLUID
    assert not np.array_equal(np.sort(p.pos[fluid], axis=0),
                              np.sort(bare.particles.pos[bare.particles.kind == FLUID], axis=0))
    sim.run()  # and the run goes on from there
    assert sim.t == pytest.approx(0.05)


def test_damping_takes_the_kinetic_energy_out():
    """Settling longer leaves less motion to damp: the fluid speed just before the reset
    falls with the settling time (tau = 4 h / c0 = 0.057 s here). Measured: to 0.27 times
    from 0.05 to 0.5 s of settling, and to 0.87 times with the damping off (tau = 1e9 s),
    so a bound of one half tells the two apart."""
    speeds = []
    for duration in (0.05, 0.5):
        solver = build_solver(_piston_tank(duration))
        peak = []
        log = SpeedLog(peak, IterationInterval(1))  # after each settling step
        settle(solver, duration, 4 * 0.2 / solver.eos.c0, {"peek": log})
        speeds.append(peak[-1][1])
    assert speeds[1] < 0.5 * speeds[0]


def test_settling_a_dam_break_is_refused():
    with pytest.raises(SceneError, match=r"time.settle = 1.0: must be 0 with a \[column\]"):
        scene_from_dict({"name": "db", "column": {"width": 0.5}, "time": {"settle": 1.0}})
