"""From a validated Scene to a ready Solver: geometry, kernel, EOS, the scheme of named
effects and the solids' rules."""

from __future__ import annotations

import math
import os

import numpy as np

from sphwave.geometry import Flume, build_flume
from sphwave.kernels import make_kernel
from sphwave.particles import Particles, kind_mask
from sphwave.physics.boundary import ModifiedDBC
from sphwave.physics.damping import DampingZone
from sphwave.physics.diffusion import FourtakasCorrection, MolteniColagrossi
from sphwave.physics.eos import TaitEOS
from sphwave.physics.filters import MLSFilter, ShepardFilter
from sphwave.physics.gradient_correction import KernelGradientCorrection
from sphwave.physics.repulsion import LennardJonesRepulsion
from sphwave.physics.viscosity import LaminarViscosity, MonaghanArtificialViscosity
from sphwave.physics.xsph import XSPH
from sphwave.scene import Scene, SceneError, piston_motion
from sphwave.scheme import DensityFloor, Scheme, Solids
from sphwave.solver import Solver


def sound_speed(scene: Scene) -> float:
    """c0 = coefsound * sqrt(g * depth)."""
    return scene.fluid.coefsound * math.sqrt(scene.fluid.gravity * scene.domain.depth)


def scheme_from_scene(scene: Scene, h: float, c0: float) -> Scheme:
    """Only the effects the scene names are built; the others stay None (the solids'
    repulsion is added by `build_solver`, which knows the solids)."""
    ph = scene.physics
    visc = ph.viscosity
    laminar = LaminarViscosity(scene.fluid.nu) if "laminar" in visc else None
    artificial = MonaghanArtificialViscosity(ph.alpha, c0, h) if "artificial" in visc else None
    diffusion = MolteniColagrossi(ph.delta, h, c0) if ph.density_diffusion != "none" else None
    hydrostatic = None
    if ph.density_diffusion == "fourtakas":  # the hydrostatic part is not diffused
        hydrostatic = FourtakasCorrection(scene.fluid.rho0 * scene.fluid.gravity / c0**2,
                                          scene.fluid.rho0, scene.fluid.gamma)
    xsph = XSPH(ph.xsph) if ph.xsph > 0.0 else None
    filters = {"mls": MLSFilter, "shepard": ShepardFilter}
    dfilter = filters[ph.density_filter](ph.filter_every) if ph.density_filter in filters else None
    walls = None
    if ph.boundary == "mdbc":
        walls = ModifiedDBC(scene.fluid.rho0, ph.filter_every,
                            open=ph.wall_surface in ("ghost", "mirror"),
                            mirror=ph.wall_surface == "mirror", touch=scene.resolution.dp)
    correction = (KernelGradientCorrection(ph.correction_min_det)
                  if ph.gradient_correction == "ccsph" else None)
    return Scheme(scene.fluid.gravity, laminar, artificial, diffusion, xsph,
                  density_filter=dfilter, walls=walls, hydrostatic=hydrostatic,
                  gradient_correction=correction)


def damping_of(scene: Scene) -> DampingZone | None:
    """The scene's damping zone (physics/damping.py), None without a [damping]. It acts
    after each step, outside the compiled pair loop, so naming it compiles nothing new."""
    zone = scene.damping
    return None if zone is None else DampingZone(zone.start, zone.x1(scene.domain.length),
                                                 zone.strength)


BYTES_PER_PARTICLE = 1024  # measured 491-536 B of arrays at the peak (docs/validation_history.md)


def estimated_particles(scene: Scene) -> int:
    """About how many particles a scene makes: the water (the column's, for a dam break)
    and ceil(2h / dp) + 1 layers of walls round the flume."""
    d, dp = scene.domain, scene.resolution.dp
    width = scene.column.width if scene.column is not None else d.length
    layers = math.ceil(2.0 * scene.resolution.coefh) + 1
    return int(width * d.depth / dp**2 + layers * (d.length + 2.0 * d.height) / dp)


def available_memory() -> int:
    """Bytes this machine can give (MemAvailable on Linux; else all physical memory)."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def check_memory(scene: Scene) -> None:
    """Refuse, before allocating anything, a scene whose arrays would not fit."""
    n = estimated_particles(scene)
    need, have = n * BYTES_PER_PARTICLE, available_memory()
    if need > have:
        raise SceneError(f"resolution.dp = {scene.resolution.dp:g}: about {n:.3g} particles, "
                         f"about {need / 2**30:.3g} GiB of arrays, more than the "
                         f"{have / 2**30:.3g} GiB this machine has available; use a larger dp")


def build_geometry(scene: Scene) -> tuple[Particles, Flume, TaitEOS]:
    """The particles, the flume's solids and the EOS of a scene (no solver)."""
    check_memory(scene)
    d, res, fl = scene.domain, scene.resolution, scene.fluid
    eos = TaitEOS(fl.rho0, sound_speed(scene), fl.gamma)
    plate = None
    if scene.plate is not None:
        pl = scene.plate
        plate = (pl.start, pl.length, pl.z_bottom(d.depth), pl.z_top(d.depth))
    column = scene.column.width if scene.column is not None else None
    profile = np.array(scene.bed.profile) if scene.bed is not None else None
    particles, flume = build_flume(d.length, d.height, d.depth, res.dp, res.coefh, eos,
                                   fl.gravity, plate, column, profile, piston_motion(scene))
    return particles, flume, eos


def solids_of(flume: Flume, rho0: float) -> Solids:
    """The solids' rules as the compiled loops read them (scheme.py); a kind owned by two
    boundaries must have the same rules in both."""
    rules: dict[int, tuple[bool, bool]] = {}
    for b in flume.boundaries:
        for k in b.kinds:
            if rules.setdefault(k, (b.clamped, b.ghosted)) != (b.clamped, b.ghosted):
                raise ValueError(f"particle kind {k}: boundaries disagree on its rules")
    clamped = kind_mask(*(k for k, (c, _) in rules.items() if c))
    ghosted = kind_mask(*(k for k, (_, g) in rules.items() if g))
    plate = flume.plate.visibility if flume.plate is not None else None
    return Solids(plate, DensityFloor(rho0, clamped), ghosted)


def repulsion_of(scene: Scene, flume: Flume) -> LennardJonesRepulsion | None:
    """Monaghan's force from the boundaries whose `repulsion_key` the scene sets to
    "lennard_jones" (physics/repulsion.py); None for none, and then it is not computed."""
    kinds = [k for b in flume.boundaries
             if getattr(scene.physics, b.repulsion_key).startswith("lennard_jones")
             for k in b.kinds]
    if not kinds:
        return None
    strength = 5.0 * scene.fluid.gravity * scene.domain.depth
    foot_x = -math.inf
    if flume.piston.motion is not None and scene.physics.piston_repulsion.endswith("+foot"):
        foot_x = flume.piston.foot_end(scene.resolution.coefh * scene.resolution.dp)
    r0 = scene.physics.repulsion_range * scene.resolution.dp
    return LennardJonesRepulsion(r0, strength, kind_mask(*kinds), foot_x)


DEVICES = ("cpu", "cuda")


def solver_class(device: str) -> type[Solver]:
    """The Solver of a device: "cpu" (Numba's parallel loops) or "cuda" (an NVIDIA GPU with
    numba-cuda, cuda/solver.py); a SceneError, naming the option, where it cannot run."""
    if device not in DEVICES:
        raise SceneError(f"--device = {device!r}: must be one of {', '.join(DEVICES)}")
    if device == "cpu":
        return Solver
    try:
        from sphwave.cuda.solver import CudaSolver, gpu_available
    except ImportError as err:
        raise SceneError(f"--device cuda: numba-cuda cannot be imported ({err}); install it "
                         "with pip install \".[cuda]\"") from None
    if not gpu_available():
        raise SceneError("--device cuda: no CUDA GPU found (numba.cuda.is_available() is "
                         "False: no NVIDIA GPU or no driver); run without --device")
    return CudaSolver


def build_solver(scene: Scene, device: str = "cpu") -> Solver:
    """The solver of `scene` on `device` (solver_class)."""
    cls = solver_class(device)
    if device == "cuda" and scene.physics.wall_surface == "mirror":
        raise SceneError("physics.wall_surface = 'mirror': not on the GPU yet (--device cuda); "
                         "run it with --device cpu, or use 'ghost' or 'continuity' on the GPU")
    if device == "cuda" and scene.physics.gradient_correction != "none":
        raise SceneError(f"physics.gradient_correction = "
                         f"{scene.physics.gradient_correction!r}: not on the GPU yet (--device "
                         "cuda); run it with --device cpu, or use 'none' on the GPU")
    res, fl = scene.resolution, scene.fluid
    h = res.coefh * res.dp
    particles, flume, eos = build_geometry(scene)
    scheme = scheme_from_scene(scene, h, eos.c0)._replace(repulsion=repulsion_of(scene, flume))
    return cls(particles, flume, make_kernel(scene.physics.kernel, h), eos, scheme,
               solids_of(flume, fl.rho0), scene.time.cfl, scene.time.density_update,
               damping=damping_of(scene), precision=res.precision)
