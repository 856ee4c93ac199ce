"""From a validated Scene to a ready Solver: geometry, kernel, EOS and the named effects."""

from __future__ import annotations

import math

from sphwave.geometry import Flume, build_flume
from sphwave.kernels import make_kernel
from sphwave.particles import FIXED, MOVING, PLATE_BOTTOM, PLATE_TOP, Particles
from sphwave.physics.boundary import ModifiedDBC
from sphwave.physics.diffusion import MolteniColagrossi
from sphwave.physics.eos import TaitEOS
from sphwave.physics.filters import MLSFilter, ShepardFilter
from sphwave.physics.repulsion import LennardJonesRepulsion, kind_mask
from sphwave.physics.viscosity import LaminarViscosity, MonaghanArtificialViscosity
from sphwave.physics.xsph import XSPH
from sphwave.scene import Physics, Scene
from sphwave.solver import Effects, Solver
from sphwave.wavemaker import GoringPiston, ImpulsivePiston


def sound_speed(scene: Scene) -> float:
    """c0 = coefsound * sqrt(g * depth)."""
    return scene.fluid.coefsound * math.sqrt(scene.fluid.gravity * scene.domain.depth)


def effects_from_scene(scene: Scene, h: float, c0: float) -> Effects:
    """Only the effects the scene names are built; the others stay None."""
    ph = scene.physics
    visc = ph.viscosity
    laminar = LaminarViscosity(scene.fluid.nu) if "laminar" in visc else None
    artificial = MonaghanArtificialViscosity(ph.alpha, c0, h) if "artificial" in visc else None
    diffusion = None
    if ph.density_diffusion != "none":  # "fourtakas": the hydrostatic part is not diffused
        slope = scene.fluid.rho0 * scene.fluid.gravity / c0**2
        diffusion = MolteniColagrossi(ph.delta, h, c0,
                                      slope if ph.density_diffusion == "fourtakas" else 0.0,
                                      scene.fluid.rho0, scene.fluid.gamma)
    xsph = XSPH(ph.xsph) if ph.xsph > 0.0 else None
    filters = {"mls": MLSFilter, "shepard": ShepardFilter}
    dfilter = filters[ph.density_filter](ph.filter_every) if ph.density_filter in filters else None
    walls = ModifiedDBC(scene.fluid.rho0, ph.filter_every) if ph.boundary == "mdbc" else None
    return Effects(laminar, artificial, diffusion, xsph, dfilter, walls=walls)


def build_geometry(scene: Scene) -> tuple[Particles, Flume, TaitEOS]:
    """The particles, the flume's solids and the EOS of a scene (no solver)."""
    d, res, fl = scene.domain, scene.resolution, scene.fluid
    eos = TaitEOS(fl.rho0, sound_speed(scene), fl.gamma)
    plate = None
    if scene.plate is not None:
        pl = scene.plate
        plate = (pl.start, pl.length, pl.z_bottom(d.depth), pl.z_top(d.depth))
    column = scene.column.width if scene.column is not None else None
    particles, flume = build_flume(d.length, d.height, d.depth, res.dp, res.coefh, eos,
                                   fl.gravity, plate, column)
    return particles, flume, eos


def repelling_kinds(physics: Physics, has_plate: bool) -> int:
    """Bit mask of the boundary kinds with the Lennard-Jones force (physics/repulsion.py);
    0 for none, and then it is not computed."""
    kinds = []
    if has_plate and physics.plate_repulsion == "lennard_jones":
        kinds += [PLATE_TOP, PLATE_BOTTOM]
    if physics.wall_repulsion == "lennard_jones":
        kinds += [FIXED, MOVING]
    return kind_mask(*kinds)


def build_solver(scene: Scene) -> Solver:
    d, res, fl = scene.domain, scene.resolution, scene.fluid
    h = res.coefh * res.dp
    particles, flume, eos = build_geometry(scene)
    c0 = eos.c0
    effects = effects_from_scene(scene, h, c0)._replace(plate=flume.plate)
    kinds = repelling_kinds(scene.physics, flume.plate is not None)
    if kinds:
        strength = 5.0 * fl.gravity * d.depth
        effects = effects._replace(repulsion=LennardJonesRepulsion(res.dp, strength, kinds))
    piston = None
    wm = scene.wavemaker
    if wm is not None and wm.kind == "goring_piston":
        piston = GoringPiston(wm.height, d.depth, fl.gravity, wm.klambda)
    elif wm is not None and wm.kind == "impulsive":
        piston = ImpulsivePiston(wm.speed, wm.duration)
    return Solver(particles, flume, make_kernel(scene.physics.kernel, h), eos, fl.gravity,
                  effects, scene.time.cfl, piston, scene.time.density_update)
