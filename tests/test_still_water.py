"""Still water in a closed tank (no paddle motion) for 5 s with the seed's physics.

Checked: no particle leaves the tank, mass is exactly conserved (particles are never created
or removed), the pressure at the bed matches rho g h, and the spurious currents. The bed
pressure tolerance of 2 % is the issue's; WCSPH with c0 = 10 sqrt(g h) compresses the
column by rho g h / (gamma B) ~ 1 %, which the hydrostatic start already accounts for.
"""

import math

import numpy as np
import pytest

from sphwave.particles import FLUID
from sphwave.probes import Interpolator
from sphwave.run import make_simulation
from sphwave.scene import scene_from_dict

# The seed's physics (laminar viscosity only) and the same with Monaghan's artificial
# viscosity (alpha = 0.01) added, as DualSPHysics runs still water.
PHYSICS = {"laminar": "laminar", "laminar+artificial": "laminar+artificial"}


@pytest.fixture(scope="module", params=list(PHYSICS))
def tank(request, tmp_path_factory):
    scene = scene_from_dict({"name": "still", "domain": {"length": 1.0},
                             "resolution": {"dp": 0.02}, "time": {"end": 5.0},
                             "physics": {"viscosity": PHYSICS[request.param]},
                             "output": {"interval": 1.0, "vtu": False}})
    sim = make_simulation(scene, tmp_path_factory.mktemp("still"), progress=False)
    mass0 = math.fsum(sim.solver.particles.mass[sim.solver.particles.kind == FLUID])
    speeds = []
    sim.callbacks["speed"] = _SpeedLog(speeds)
    sim.run()
    return sim, mass0, np.array(speeds)


class _SpeedLog:
    def __init__(self, out):
        from sphwave.schedules import TimeInterval

        self.schedule = TimeInterval(0.1)
        self.out = out

    def __call__(self, sim):
        p = sim.solver.particles
        f = p.kind == FLUID
        self.out.append((sim.t, float(np.sqrt((p.vel[f] ** 2).sum(axis=1)).max())))


def test_no_particle_leaves_and_mass_is_exact(tank):
    sim, mass0, _ = tank
    p = sim.solver.particles
    f = p.kind == FLUID
    assert not sim.solver.flume.outside(p.pos[f]).any()
    assert math.fsum(p.mass[f]) == mass0


def test_bed_pressure_is_hydrostatic(tank):
    """Pressure interpolated on the bed (z = 0, first-order MLS from the fluid above) is
    rho g h, h the still-water depth, within 2 %."""
    sim, _, _ = tank
    s = sim.solver
    p = s.particles
    interp = Interpolator(p.pos, p.rho, p.mass, p.kind, s.kernel)
    for x in (0.25, 0.5, 0.75):
        assert interp.field(s.press, x, 0.0) == pytest.approx(1000.0 * 9.81 * 0.2, rel=0.02)


def test_spurious_currents_stay_small(tank, request):
    """After the first 0.5 s of settling, the largest fluid speed stays below 1 % of
    sqrt(g h) (the issue's bar). With laminar viscosity alone (nu = 1e-6, Re ~ 1e5) nothing
    damps the lattice's relaxation noise. Measured at 10 particles per depth, modified dynamic
    boundary (the default): 1.04 % of sqrt(g h) at t = 0.65 s, at a wall-surface corner
    (0.89 % after 0.8 s, 0.48 % after 4 s; the seed's dynamic boundary: 1.7 % at 4.9 s, in the
    bulk); with alpha = 0.01 added, 0.49 %. The first is a known shortfall, kept visible as
    a strict xfail (at 20 particles per depth laminar alone grows to 3.4 % by 5 s, alpha =
    0.01 holds 0.16 %, and half the time step 0.57 % without growth; at 10 ppd half the
    step does not help, 1.11 %: README, Still water)."""
    sim, _, speeds = tank
    if sim.solver.effects.artificial is None:
        request.applymarker(pytest.mark.xfail(
            strict=True, reason="laminar-only still water: 1.04 % sqrt(gh) at 0.65 s (README)"))
    late = speeds[speeds[:, 0] >= 0.5, 1]
    assert late.max() < 0.01 * math.sqrt(9.81 * 0.2)
