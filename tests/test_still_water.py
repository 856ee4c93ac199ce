"""Still water in a closed tank (no paddle motion) for 5 s with the seed's physics, after 1 s
of damped settling before t = 0 (time.settle, sphwave/settling.py).

Checked: no particle leaves the tank, mass is exactly conserved (particles are never created
or removed), the pressure at the bed matches rho g h, and the spurious currents. The bed
pressure tolerance of 2 % is the issue's; WCSPH with c0 = 10 sqrt(g h) compresses the
column by rho g h / (gamma B) ~ 1 %, which the hydrostatic start already accounts for.
"""

import math

import numpy as np
import pytest
from conftest import SpeedLog

from sphwave.particles import FLUID
from sphwave.probes import Cloud, field
from sphwave.run import make_simulation
from sphwave.scene import scene_from_dict
from sphwave.schedules import TimeInterval

# The seed's physics (laminar viscosity only), the same with Monaghan's Lennard-Jones force
# from the walls (physics.wall_repulsion), and with Monaghan's artificial viscosity
# (alpha = 0.01) added, as DualSPHysics runs still water. Each settles for 1 s first: from
# the bare lattice the surface particle at each wall drops one spacing at 2.3 % sqrt(g h) in
# the first 0.25 s (docs/validation_history.md, Still water).
PHYSICS = {
    "laminar": {"viscosity": "laminar"},
    "laminar, wall repulsion": {"viscosity": "laminar", "wall_repulsion": "lennard_jones"},
    "laminar+artificial": {"viscosity": "laminar+artificial"},
}


@pytest.fixture(scope="module", params=list(PHYSICS))
def tank(request, tmp_path_factory):
    scene = scene_from_dict({"name": "still", "domain": {"length": 1.0},
                             "resolution": {"dp": 0.02}, "time": {"end": 5.0, "settle": 1.0},
                             "physics": PHYSICS[request.param],
                             "output": {"interval": 1.0, "vtu": False}})
    sim = make_simulation(scene, tmp_path_factory.mktemp("still"), progress=False)
    mass0 = math.fsum(sim.solver.particles.mass[sim.solver.particles.kind == FLUID])
    speeds = []
    # every 0.01 s: the start-up peaks last about 0.05 s
    sim.callbacks["speed"] = SpeedLog(speeds, TimeInterval(0.01))
    sim.run()
    return sim, mass0, np.array(speeds)


def test_no_particle_leaves_and_mass_is_exact(tank):
    sim, mass0, _ = tank
    p = sim.solver.particles
    f = p.kind == FLUID
    assert not sim.solver.flume.escaped(p.pos[f]).any()
    assert math.fsum(p.mass[f]) == mass0


def test_bed_pressure_is_hydrostatic(tank):
    """Pressure interpolated on the bed (z = 0, first-order MLS from the fluid above) is
    rho g h, h the still-water depth, within 2 %."""
    sim, _, _ = tank
    s = sim.solver
    cloud = Cloud.of_solver(s)
    for x in (0.25, 0.5, 0.75):
        bed = field(cloud, s.kernel, None, s.press, x, 0.0)
        assert bed == pytest.approx(1000.0 * 9.81 * 0.2, rel=0.02)


def test_spurious_currents_stay_small(tank):
    """From t = 0 to 5 s the largest fluid speed stays below 1 % of sqrt(g h) (the issue's
    bar). Measured at 10 particles per depth with the Verlet density update (the default)
    after 1 s of settling, 2026-12-15: the seed's physics 0.64 %, with the walls' repulsion
    0.68 %, with alpha = 0.01 0.43 % (20 particles per depth, the seed's physics: 0.35 %).
    Unsettled, the seed's physics peaks at 2.3 % at 0.15 s and 1.007 % at 0.65 s; the seed's
    own density update (time.density_update = "midpoint") grows a sound mode to 1.64 % by
    4.6 s (docs/validation_history.md, Still water)."""
    _, _, speeds = tank
    assert speeds[0, 0] == 0.0  # the log starts at t = 0: settling is not counted in it
    assert speeds[:, 1].max() < 0.01 * math.sqrt(9.81 * 0.2)


def test_surface_gauges_read_the_level_up_to_the_walls(tmp_path):
    """Still water, 1 m tank at 10 ppd: the kernel-sum surface at dp/4 and dp from the
    piston's face and the end wall, and mid-tank, within dp/10 of the still level, on the
    bare lattice and after 1 s of damped settling (probes._kernel_sum counts the kernel a
    wall cuts off; without it, dp/4 from a wall read 1.03 dp low on the lattice and 1.06 dp
    settled, dp from it 0.27 and 0.29 dp; now at most 0.07 dp)."""
    from sphwave.build import build_solver
    from sphwave.probes import free_surface

    dp, depth, length = 0.02, 0.2, 1.0
    scene = scene_from_dict({"name": "still", "domain": {"length": length},
                             "resolution": {"dp": dp}, "time": {"end": 0.01, "settle": 1.0},
                             "output": {"vtu": False}})
    xs = [dp / 4, dp, 0.5 * length, length - dp, length - dp / 4]
    bare = build_solver(scene)
    settled = make_simulation(scene, tmp_path, progress=False).solver
    for solver in (bare, settled):
        cloud = Cloud.of_solver(solver)
        eta = [free_surface(cloud, solver.kernel, None, x) - depth for x in xs]
        assert np.abs(eta).max() < dp / 10, eta
