"""Scene files: TOML -> validated, frozen dataclasses (and back).

Each dataclass field carries its own parser/validator in ``field.metadata``,
so the dataclasses below *are* the schema: defaults, types and allowed ranges.
"""

from __future__ import annotations

import copy
import math
import operator
import os
import re
import tempfile
import tomllib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field, fields
from fractions import Fraction
from pathlib import Path
from typing import Any

import tomli_w

from sphwave.wavemakers import (
    ABSORPTION,
    KINDS,
    THEORIES,
    GoringPiston,
    Motion,
    WavemakerError,
    paddle,
)

Parser = Callable[[str, Any], Any]


class SceneError(ValueError):
    """Invalid scene file, key or value."""


# --- field helpers: each returns a dataclass field whose metadata parses a raw value


def _invalid(path: str, value: Any, rule: str) -> SceneError:
    return SceneError(f"{path} = {value!r}: {rule}")


def _type_error(path: str, expected: str, value: Any) -> SceneError:
    return SceneError(
        f"{path}: expected {expected}, got {value!r} ({type(value).__name__})"
    )


def _spec(default: Any, parse: Parser, allowed: str, doc: str, unit: str = "") -> Any:
    """A field whose metadata parses a raw value and documents the key (docs/scenes.md)."""
    return field(default=default,
                 metadata={"parse": parse, "allowed": allowed, "doc": doc, "unit": unit})


_OPS = {">": operator.gt, ">=": operator.ge, "<": operator.lt, "<=": operator.le}


def _number(kind: type, bounds: Sequence[str] = ()) -> Parser:
    """Parser for an int or float; ``bounds`` are strings like ``"> 0"``."""
    tests = [(_OPS[op], float(lim)) for op, lim in (b.split() for b in bounds)]
    accepted = (int, float) if kind is float else (int,)

    def parse(path: str, value: Any) -> Any:
        if isinstance(value, bool) or not isinstance(value, accepted):
            raise _type_error(
                path, "a number" if kind is float else "an integer", value
            )
        if not math.isfinite(value):
            raise _invalid(path, value, "must be a finite number")
        if not all(op(value, lim) for op, lim in tests):
            raise _invalid(path, value, "must be " + " and ".join(bounds))
        return kind(value)

    return parse


def _float(default: float, *bounds: str, doc: str, unit: str = "") -> Any:
    return _spec(default, _number(float, bounds), " and ".join(bounds) or "any number",
                 doc, unit)


def _int(default: int, *bounds: str, doc: str) -> Any:
    return _spec(default, _number(int, bounds), "an integer " + " and ".join(bounds), doc)


def _bool(default: bool, doc: str) -> Any:
    def parse(path: str, value: Any) -> bool:
        if not isinstance(value, bool):
            raise _type_error(path, "a boolean (true/false)", value)
        return value

    return _spec(default, parse, "true, false", doc)


def _string(path: str, value: Any) -> str:
    if not isinstance(value, str):
        raise _type_error(path, "a string", value)
    return value


def _choice(default: str, *options: str, doc: str) -> Any:
    def parse(path: str, value: Any) -> str:
        if _string(path, value) not in options:
            raise _invalid(
                path, value, "must be one of " + ", ".join(map(repr, options))
            )
        return value

    return _spec(default, parse, ", ".join(f'"{o}"' for o in options), doc)


def _name(default: str, doc: str) -> Any:
    def parse(path: str, value: Any) -> str:
        if not re.fullmatch(r"[A-Za-z0-9_-]+", _string(path, value)):
            raise _invalid(
                path, value, "must be a non-empty string of letters, digits, '_' or '-'"
            )
        return value

    return _spec(default, parse, "letters, digits, _ and -", doc)


def _floats(default: tuple[float, ...], doc: str, unit: str) -> Any:
    def parse(path: str, value: Any) -> tuple[float, ...]:
        if not isinstance(value, list | tuple) or not value:
            raise _type_error(path, "a non-empty list of numbers", value)
        item = _number(float)
        return tuple(item(f"{path}[{i}]", v) for i, v in enumerate(value))

    return _spec(default, parse, "a non-empty list of numbers", doc, unit)


def _vertices(default: tuple[tuple[float, float], ...], doc: str, least: int = 2) -> Any:
    wanted = {1: "one [x, z] pair", 2: "two [x, z] pairs"}[least]

    def parse(path: str, value: Any) -> tuple[tuple[float, float], ...]:
        if not isinstance(value, list | tuple) or len(value) < least:
            raise _type_error(path, f"a list of at least {wanted}", value)
        item = _number(float)
        out = []
        for i, pair in enumerate(value):
            if not isinstance(pair, list | tuple) or len(pair) != 2:
                raise _type_error(f"{path}[{i}]", "an [x, z] pair of numbers", pair)
            out.append((item(f"{path}[{i}][0]", pair[0]), item(f"{path}[{i}][1]", pair[1])))
        return tuple(out)

    return _spec(default, parse, f"a list of at least {wanted}", doc, "m")


_PLATE_TOP = {"B": 0.5, "C": 0.75, "D": 1.0}  # top-face height as a fraction of depth


def _position(default: str, doc: str) -> Any:
    def parse(path: str, value: Any) -> str | float:
        if isinstance(value, str) and value in ("A", *_PLATE_TOP):
            return value
        if isinstance(value, int | float) and not isinstance(value, bool):
            return _number(float)(path, value)
        raise _invalid(
            path, value, "must be 'A', 'B', 'C', 'D' or a number (top-face height in m)"
        )

    return _spec(default, parse, '"A", "B", "C", "D" or a number (m)', doc)


# --- schema: each key's default, allowed values and meaning (docs/scenes.md is made from it)


@dataclass(frozen=True)
class Domain:
    """The flume: a piston at x = 0, an end wall at x = length, water to the still depth."""

    length: float = _float(30.0, "> 0", unit="m", doc="from the piston's rest position to "
                           "the end wall; a multiple of resolution.dp")
    height: float = _float(0.35, "> 0", unit="m", doc="height of the walls")
    depth: float = _float(0.2, "> 0", unit="m", doc="still-water depth h (a dam break's "
                          "column height); a multiple of resolution.dp, < height")


@dataclass(frozen=True)
class Resolution:
    """Particle spacing and smoothing length. coefh defaults to 2.0, not the 1.3 common in
    DualSPHysics: with 1.3 (about 21 neighbours) the solitary wave loses 20-25 % of its
    height within 20 depths and still water carries currents of ~5 % sqrt(g h); see
    "Smoothing length" in docs/method.md."""

    dp: float = _float(0.02, "> 0", unit="m", doc="particle spacing; must divide "
                       "domain.depth and domain.length (and column.width)")
    coefh: float = _float(2.0, ">= 0.5", "<= 3", doc="smoothing length h = coefh dp; "
                          "the kernel reaches 2h")
    precision: str = _choice("float64", "float64", "float32", doc="the pair loop's data "
                             "and arithmetic; positions, time and the state stay float64 "
                             "(\"Precision\" in docs/method.md)")


@dataclass(frozen=True)
class Fluid:
    """Fluid properties and the Tait equation of state's parameters."""

    rho0: float = _float(1000.0, "> 0", unit="kg/m^3", doc="reference density")
    coefsound: float = _float(10.0, "> 0", doc="sound speed c0 = coefsound sqrt(g depth)")
    nu: float = _float(1e-6, ">= 0", unit="m^2/s", doc="kinematic viscosity (laminar "
                       "viscosity)")
    gravity: float = _float(9.81, "> 0", unit="m/s^2", doc="acceleration of gravity, "
                            "downwards")
    gamma: float = _float(7.0, ">= 1", doc="Tait exponent: p = B ((rho/rho0)^gamma - 1)")


@dataclass(frozen=True)
class Physics:
    """The numerical model: each effect is computed only when named (docs/method.md)."""

    kernel: str = _choice("wendland", "cubic", "wendland", doc="the smoothing kernel: "
                          "Wendland C2 by default, the seed's cubic spline pairs (clumps) "
                          "at h = 2 dp")
    viscosity: str = _choice("laminar", "laminar", "artificial", "laminar+artificial", "none",
                             doc="laminar (the seed, after Rogers & Dalrymple 2004), "
                             "Monaghan's artificial viscosity, both, or none")
    alpha: float = _float(0.01, ">= 0", doc="artificial viscosity coefficient")
    density_filter: str = _choice("mls", "mls", "shepard", "none", doc="density "
                                  "re-initialisation every filter_every steps")
    filter_every: int = _int(30, ">= 1", doc="steps between density filters and wall "
                             "resets")
    xsph: float = _float(0.5, ">= 0", "<= 1", doc="XSPH factor epsilon (Monaghan 1989); 0: "
                         "none")
    density_diffusion: str = _choice("none", "none", "molteni", "fourtakas", doc="delta-SPH "
                                     "density diffusion: Molteni & Colagrossi 2009, or with "
                                     "Fourtakas et al.'s (2019) hydrostatic correction")
    delta: float = _float(0.1, ">= 0", "<= 1", doc="density diffusion coefficient")
    gradient_correction: str = _choice("none", "none", "ccsph", doc="the fluid pairs' "
                                       "kernel gradient corrected by their mean matrix "
                                       "[(M_a + M_b)/2]^-1 (CCSPH: Bonet & Lok 1999, Schulze "
                                       "et al. 2025; physics/gradient_correction.py), "
                                       "against the damping of waves; experimental: not "
                                       "stable in the wave cases yet (docs/method.md)")
    correction_min_det: float = _float(0.4, "> 0", "<= 1", doc="ccsph: a fluid particle "
                                       "whose det M is below this (the free surface) takes "
                                       "M = I")
    plate_repulsion: str = _choice("lennard_jones", "none", "lennard_jones", doc="Monaghan's "
                                   "(1994) short-range force from a thin plate's particles "
                                   "(only with a [plate])")
    wall_repulsion: str = _choice("none", "none", "lennard_jones", doc="the same force from "
                                  "the bed, the end wall and a standing piston (impulsive "
                                  "and steep pistons: docs/validation_history.md, Hard cases)")
    piston_repulsion: str = _choice("lennard_jones", "none", "lennard_jones",
                                    "lennard_jones+foot", doc="the same force from a moving "
                                    "piston (without it fluid crossed the stopped piston's "
                                    "face; docs/method.md, Wall repulsion); +foot: also from "
                                    "the bed within a kernel support of its stroke, where a "
                                    "fine spacing lets the paddle squeeze fluid into the bed")
    repulsion_range: float = _float(1.0, "> 0", "<= 1", doc="the range r0 of that force "
                                    "(every kind that has it) in particle spacings: 1 acts "
                                    "on any fluid closer than the lattice's spacing; less "
                                    "only on fluid pressed closer than that to a solid "
                                    "(docs/method.md, Wall repulsion)", unit="dp")
    boundary: str = _choice("mdbc", "dbc", "mdbc", doc="wall density: by continuity only "
                            "(dbc, Crespo et al. 2007, the seed) or also reset from a "
                            "mirrored ghost node (mdbc, English et al. 2021; needs a "
                            "density_filter)")
    wall_surface: str = _choice("continuity", "continuity", "ghost", "mirror", doc="with mdbc, "
                                "the walls near the free surface: density by continuity (a dry "
                                "wall becomes a lid that pushes climbing water back); or every "
                                "step from the ghost node with the support's empty part at "
                                "p = 0 (ghost: water climbs walls; still water stands 0.2 dp "
                                "low at a wall at 10 ppd); or that, with each such wall also "
                                "as present as the fluid at its ghost and moving as its mirror "
                                "image (mirror: water climbs to the wall itself; CPU only); "
                                "docs/method.md, Contact line")


@dataclass(frozen=True)
class Time:
    """Run length, time step and the damped settling before t = 0 (settling.py)."""

    end: float = _float(14.0, "> 0", unit="s", doc="simulated time")
    cfl: float = _float(0.2, "> 0", "<= 1", doc="CFL number of the time step")
    dt_min: float = _float(1e-8, "> 0", unit="s", doc="the watchdog stops a run whose step "
                           "falls below this")
    density_update: str = _choice("verlet", "verlet", "midpoint", doc="verlet: density "
                                  "stepped like a position; midpoint: the seed's Eq. 12, "
                                  "which lets sound waves grow in still water")
    settle: float = _float(0.0, ">= 0", unit="s", doc="damped settling of the lattice before "
                           "t = 0 (0: none)")


@dataclass(frozen=True)
class Wavemaker:
    """The piston's motion (sphwave/wavemakers/): a solitary wave, an impulsive start, or a
    regular, irregular or focused wave train."""

    kind: str = _choice("goring_piston", *KINDS,
                        doc="goring_piston: a solitary wave of `height`; impulsive: constant "
                        "`speed` for `duration`; regular: `height`, `period`, `order`; "
                        "irregular: a JONSWAP sea of Hm0 = `height`, Tp = `period`; focused: a "
                        "NewWave group of linear `crest` at `focus_x`, `focus_t`; none: the "
                        "piston stands")
    height: float = _float(0.024, "> 0", unit="m", doc="goring_piston: solitary wave height "
                           "H; regular: wave height H; irregular: Hm0; < domain.depth")
    klambda: float = _float(3.8, "> 0", doc="the paddle's duration in units of the wave's "
                            "width (Goring 1978)")
    theory: str = _choice("boussinesq", *THEORIES, doc="the solitary wave whose profile and "
                          "celerity the paddle follows (wavemakers/goring.py)")
    count: int = _int(1, ">= 1", doc="solitary waves, one after another")
    spacing: float = _float(0.0, ">= 0", unit="s", doc="time between waves (0: one wave's "
                            "paddle motion)")
    speed: float = _float(0.2, "> 0", unit="m/s", doc="impulsive: the piston's speed")
    duration: float = _float(1.0, "> 0", unit="s", doc="impulsive: how long it moves; "
                             "irregular: how long it makes the sea (then it ramps to rest)")
    period: float = _float(1.2, "> 0", unit="s", doc="regular: the period T; irregular, "
                           "focused: the peak period Tp")
    order: int = _int(2, ">= 1", doc="regular: 1 (Biesel) or 2 (with the second-order "
                      "stroke `second_order` names, which cancels the free second "
                      "harmonic)")
    second_order: str = _choice("schaffer", "madsen", "schaffer", doc="regular, order 2: "
                                "the paddle's second-order stroke, the full theory with the "
                                "evanescent modes (Schaffer 1996; at kh = 1 3.6 times "
                                "Madsen's; theory/piston_second_order.py) or Madsen's (1971) "
                                "long-wave one, which leaves a free second harmonic beyond "
                                "shallow water")
    ramp: float = _float(2.0, ">= 0", doc="regular, irregular, focused: the ramp from and to "
                         "rest, in (peak) periods")
    gamma: float = _float(3.3, ">= 1", doc="irregular, focused: JONSWAP's peak enhancement "
                          "(1: Pierson-Moskowitz)")
    components: int = _int(128, ">= 1", doc="irregular, focused: the spectrum's components, "
                           "spread evenly over 0.5-3 peak frequencies (theory/spectra.py)")
    seed: int = _int(1, ">= 0", doc="irregular: the random phases' seed (the same seed, the "
                     "same paddle motion bit for bit)")
    crest: float = _float(0.02, "> 0", unit="m", doc="focused: the linear crest at the focus")
    focus_x: float = _float(4.0, "> 0", unit="m", doc="focused: where the components meet")
    focus_t: float = _float(10.0, "> 0", unit="s", doc="focused: when they meet")
    absorption: str = _choice("none", *ABSORPTION, doc="regular, irregular, focused: awas "
                              "also absorbs the waves coming back to the paddle "
                              "(wavemakers/absorbing.py)")


@dataclass(frozen=True)
class Plate:
    """A submerged horizontal plate (boundaries/plate.py)."""

    position: str | float = _position("B", doc="A: on the bed; B, C, D: top face at 1/2, "
                                      "3/4, 1 depth (the seed); or the top face's height")
    start: float = _float(8.0, ">= 0", unit="m", doc="x of its upstream end")
    length: float = _float(4.0, "> 0", unit="m", doc="length along the flume")
    thickness: float = _float(0.02, "> 0", unit="m", doc="thickness")

    def z_top(self, depth: float) -> float:
        """Top-face height [m] above the bed."""
        if self.position == "A":
            return self.thickness
        if isinstance(self.position, str):
            return _PLATE_TOP[self.position] * depth
        return self.position

    def z_bottom(self, depth: float) -> float:
        """Bottom-face height [m] above the bed."""
        return self.z_top(depth) - self.thickness


@dataclass(frozen=True)
class Bed:
    """A sloping bed (boundaries/beach.py); without a [bed] the bed is flat, z = 0."""

    profile: tuple[tuple[float, float], ...] = _vertices(
        ((0.0, 0.0), (1.0, 0.0)), doc="vertices [[x, z], ...] from the piston's foot [0, 0] "
        "to the end wall, x increasing, the first segment flat beyond the piston's stroke")


@dataclass(frozen=True)
class Damping:
    """A damping zone at the far end that absorbs the waves (physics/damping.py)."""

    start: float = _float(10.0, ">= 0", unit="m", doc="x where it starts")
    end: float = _float(0.0, ">= 0", unit="m", doc="x where it is strongest, and stays so "
                        "to the end wall (0: domain.length)")
    strength: float = _float(10.0, "> 0", unit="1/s", doc="the velocities' relaxation rate "
                             "at `end`, beta; it grows as ((x - start) / (end - start))^2")

    def x1(self, length: float) -> float:
        return self.end if self.end > 0.0 else length


@dataclass(frozen=True)
class Column:
    """A dam break: a water column against the left wall instead of a full flume."""

    width: float = _float(0.5, "> 0", unit="m", doc="the column's width (its height is "
                          "domain.depth); a multiple of resolution.dp")


@dataclass(frozen=True)
class Gauges:
    """Free-surface gauges sampled into timeseries.h5 /gauges."""

    x: tuple[float, ...] = _floats((6.0, 10.0, 14.0), unit="m", doc="positions, beyond the "
                                   "piston's stroke and before the end wall")
    interval: float = _float(0.01, "> 0", unit="s", doc="sampling interval (also of the "
                             "diagnostics, the plate's and the run-up's records)")


@dataclass(frozen=True)
class Probes:
    """Pressure sensors on the solids' faces sampled into timeseries.h5 /probes
    (sensors.py)."""

    points: tuple[tuple[float, float], ...] = _vertices(
        (), least=1, doc="centres [[x, z], ...], each within dp of a wall's or the plate's "
        "face (moved onto it)")
    size: float = _float(0.0, ">= 0", unit="m", doc="the sensor's length along its face, "
                         "over which it averages (0: a point)")
    interval: float = _float(0.0, ">= 0", unit="s", doc="sampling interval (0: every time "
                             "step)")


@dataclass(frozen=True)
class Output:
    """What is written and how often."""

    interval: float = _float(0.1, "> 0", unit="s", doc="VTU snapshots and timeseries.h5 "
                             "flushes")
    vtu: bool = _bool(True, doc="write particles_NNNNNN.vtu and particles.pvd")
    checkpoint: float = _float(600.0, ">= 0", unit="s", doc="wall time between checkpoints "
                               "(0: only when stopped by a signal)")


@dataclass(frozen=True)
class Scene:
    """A complete scene; optional sections are ``None`` when absent."""

    name: str = _name("solitary_flume", doc="the scene's name: outputs/<name>/ by "
                      "default")
    domain: Domain = field(default_factory=Domain, metadata={"section": Domain})
    resolution: Resolution = field(
        default_factory=Resolution, metadata={"section": Resolution}
    )
    fluid: Fluid = field(default_factory=Fluid, metadata={"section": Fluid})
    physics: Physics = field(default_factory=Physics, metadata={"section": Physics})
    time: Time = field(default_factory=Time, metadata={"section": Time})
    output: Output = field(default_factory=Output, metadata={"section": Output})
    wavemaker: Wavemaker | None = field(default=None, metadata={"section": Wavemaker})
    plate: Plate | None = field(default=None, metadata={"section": Plate})
    gauges: Gauges | None = field(default=None, metadata={"section": Gauges})
    probes: Probes | None = field(default=None, metadata={"section": Probes})
    column: Column | None = field(default=None, metadata={"section": Column})
    damping: Damping | None = field(default=None, metadata={"section": Damping})
    bed: Bed | None = field(default=None, metadata={"section": Bed})

    def __post_init__(self) -> None:
        """Every key and every cross-check is validated whenever a scene is made, also by
        `dataclasses.replace` (the command line's --end-time, the studies)."""
        for f in fields(self):
            section, cls = getattr(self, f.name), f.metadata.get("section")
            if cls is None:
                f.metadata["parse"](f.name, section)  # a top-level key (the name)
                continue
            if section is None:
                continue
            for g in fields(cls):
                g.metadata["parse"](f"{f.name}.{g.name}", getattr(section, g.name))
        _cross_check(self)


# --- conversion


def _keys(cls: type) -> list[str]:
    return [f.name for f in fields(cls)]


def _unknown(path: str, cls: type, section: str | None) -> SceneError:
    where = f"keys in [{section}]" if section else "top-level keys"
    return SceneError(f"unknown key {path!r}; allowed {where}: {', '.join(_keys(cls))}")


def _build(cls: type, section: str, raw: Any) -> Any:
    if not isinstance(raw, Mapping):
        raise _type_error(section, "a table", raw)
    for key in raw:
        if key not in _keys(cls):
            raise _unknown(f"{section}.{key}", cls, section)
    return cls(
        **{
            f.name: f.metadata["parse"](f"{section}.{f.name}", raw[f.name])
            for f in fields(cls)
            if f.name in raw
        }
    )


def _cross_check(s: Scene) -> None:
    """Constraints that involve more than one key."""
    d, dp = s.domain, s.resolution.dp
    if s.column is not None and s.column.width > d.length:
        raise _invalid("column.width", s.column.width,
                       f"must be <= domain.length ({d.length:g})")
    if s.column is not None and s.time.settle > 0.0:
        raise _invalid("time.settle", s.time.settle,
                       "must be 0 with a [column]: the column would collapse while settling")
    if d.depth >= d.height:
        raise _invalid(
            "domain.depth", d.depth, f"must be < domain.height ({d.height:g})"
        )
    if d.depth / dp < 4:
        raise _invalid(
            "resolution.dp",
            dp,
            f"too coarse: need domain.depth / dp >= 4 (dp <= {d.depth / 4:g})",
        )
    _check_spacing(s, dp)
    if s.wavemaker and s.wavemaker.height >= d.depth:
        raise _invalid(
            "wavemaker.height",
            s.wavemaker.height,
            f"must be < domain.depth ({d.depth:g})",
        )
    if (w := s.wavemaker) and w.kind == "goring_piston" and 0.0 < w.spacing:
        one = GoringPiston(w.height, d.depth, s.fluid.gravity, w.klambda, w.theory).duration
        if w.spacing < one:
            raise _invalid("wavemaker.spacing", w.spacing,
                           f"must be 0 or >= one wave's paddle motion, {one:.4g} s (shorter, "
                           "the waves overlap at the paddle)")
    _check_paddle(s)
    if (z := s.damping) is not None:
        x1 = z.x1(d.length)
        if x1 > d.length:
            raise _invalid("damping.end", z.end,
                           f"must be inside the flume, <= domain.length ({d.length:g})")
        if not z.start < x1:
            raise _invalid("damping.start", z.start,
                           f"must be < damping.end ({x1:g}) and inside the flume "
                           f"(domain.length = {d.length:g})")
        if z.start <= _piston_stroke(s):
            raise _invalid("damping.start", z.start,
                           f"must lie beyond the piston's stroke ({_piston_stroke(s):.4g} m)")
    if p := s.plate:
        if p.length < dp:
            raise _invalid("plate.length", p.length,
                           f"must be >= resolution.dp ({dp:g}): the plate needs at least one "
                           "particle along it")
        if p.start + p.length > d.length:
            raise _invalid(
                "plate.length",
                p.length,
                f"plate.start + plate.length = {p.start + p.length:g} exceeds "
                f"domain.length ({d.length:g})",
            )
        bottom, top = p.z_bottom(d.depth), p.z_top(d.depth)
        if bottom < 0:
            raise _invalid(
                "plate.position",
                p.position,
                f"bottom face at z = {bottom:g} m is below the bed; "
                f"the top face must be >= plate.thickness ({p.thickness:g})",
            )
        if top > d.height:
            raise _invalid(
                "plate.position",
                p.position,
                f"top face at z = {top:g} m is above domain.height ({d.height:g})",
            )
    if s.physics.boundary == "mdbc" and s.physics.density_filter == "none":
        raise _invalid(
            "physics.boundary",
            "mdbc",
            'needs a density filter (physics.density_filter = "mls" or "shepard"): without '
            "one the ghost nodes copy the fluid's unfiltered density noise into the walls "
            "and it grows (measured: still water at 20 ppd reached 51 % of sqrt(g h) in "
            '0.5 s); use physics.boundary = "dbc" to run without a filter',
        )
    if s.bed is not None:
        _check_bed(s)
    if s.probes is not None:
        _check_probes(s)
    if s.gauges:
        travel = _piston_stroke(s)
        for x in s.gauges.x:
            if not 0 < x < d.length:
                raise _invalid(
                    "gauges.x",
                    list(s.gauges.x),
                    f"{x:g} is outside the domain; each x must be > 0 and "
                    f"< domain.length ({d.length:g})",
                )
            if x <= travel:
                raise _invalid("gauges.x", list(s.gauges.x),
                               f"{x:g} is inside the piston once it has moved: each x must "
                               f"be beyond its stroke ({travel:.4g} m)")


def _check_probes(s: Scene) -> None:
    """Sensors inside the flume's box (on a face: checked against the solids when the flume
    is built, sensors.place_sensors)."""
    d = s.domain
    for i, (x, z) in enumerate(s.probes.points):
        if not (0.0 <= x <= d.length and 0.0 <= z <= d.height):
            raise _invalid(f"probes.points[{i}]", [x, z],
                           f"outside the flume: each point needs 0 <= x <= domain.length "
                           f"({d.length:g}) and 0 <= z <= domain.height ({d.height:g})")


def _check_spacing(s: Scene, dp: float) -> None:
    """The particles fill whole spacings: dp must divide the depth and the length (and a dam
    break's column), or the water would stand at round(depth / dp) dp, not at the depth the
    gauges measure from. The tolerance, 1e-5 of the count, accepts a spacing written to six
    digits (0.0285714 for 0.2 / 7: the depth is then off by 1.4 micrometres)."""
    d = s.domain
    sizes = [("domain.depth", d.depth), ("domain.length", d.length)]
    if s.column is not None:
        sizes.append(("column.width", s.column.width))
    off = [(key, size, size / dp) for key, size in sizes
           if abs(size / dp - round(size / dp)) > 1e-5 * max(1.0, size / dp)
           or round(size / dp) < 1]
    if not off:
        return
    key, size, n = off[0]
    common = _common_divisor(*(size for _, size in sizes))
    k = common / dp
    near = sorted({common / max(1, math.floor(k)), common / max(1, math.ceil(k))})
    names = " and ".join(key for key, _ in sizes)
    raise _invalid("resolution.dp", dp,
                   f"must divide {key} = {size:g} m ({n:.4g} spacings: the particles would "
                   f"fill {max(1, round(n)) * dp:.6g} m); the nearest spacings that divide "
                   f"{names}: {' and '.join(f'{v:.6g}' for v in near)}")


def _common_divisor(*sizes: float) -> float:
    """The largest length that divides all `sizes` (as the decimals they are written in)."""
    fracs = [Fraction(repr(v)).limit_denominator(10**9) for v in sizes]
    den = math.lcm(*(f.denominator for f in fracs))
    return math.gcd(*(int(f * den) for f in fracs)) / den


def piston_motion(s: Scene) -> Motion | None:
    """The scene's paddle (sphwave/wavemakers/; None: the piston stands)."""
    try:
        return paddle(s.wavemaker, s.domain.depth, s.fluid.gravity)
    except WavemakerError as e:
        raise SceneError(str(e)) from None


def _piston_stroke(s: Scene) -> float:
    """The piston's largest forward travel (wavemakers/)."""
    motion = piston_motion(s)
    return 0.0 if motion is None else motion.stroke


def _check_paddle(s: Scene) -> None:
    """The paddle can make the wave, and its travel either way fits the flume."""
    motion, w = piston_motion(s), s.wavemaker
    if motion is None:
        return
    if motion.stroke + motion.back > 0.5 * s.domain.length:
        raise _invalid(f"wavemaker.{'crest' if w.kind == 'focused' else 'height'}",
                       w.crest if w.kind == "focused" else w.height,
                       f"the piston would travel {motion.stroke + motion.back:.4g} m, more "
                       f"than half the flume (domain.length = {s.domain.length:g})")
    if w.kind == "focused" and not w.focus_x < s.domain.length:
        raise _invalid("wavemaker.focus_x", w.focus_x,
                       f"must be inside the flume, < domain.length ({s.domain.length:g})")


def _check_bed(s: Scene) -> None:
    """A profile from the piston's foot (0, 0) to the end wall, x increasing, inside the
    flume, flat where the piston travels."""
    pts, d = s.bed.profile, s.domain
    key, shown = "bed.profile", [list(p) for p in s.bed.profile]
    if pts[0] != (0.0, 0.0):
        raise _invalid(key, shown,
                       f"must start at the piston's foot, [0, 0], not {list(pts[0])}")
    for (x0, _), (x1, _) in zip(pts, pts[1:], strict=False):
        if not x1 > x0:
            raise _invalid(key, shown,
                           f"x must increase from vertex to vertex ({x0:g} then {x1:g})")
    if not math.isclose(pts[-1][0], d.length, rel_tol=1e-9):
        raise _invalid(key, shown,
                       f"must end at the end wall, x = domain.length ({d.length:g}), "
                       f"not x = {pts[-1][0]:g}")
    for x, z in pts:
        if not 0.0 <= z < d.height:
            raise _invalid(key, shown,
                           f"z = {z:g} at x = {x:g}: each z must be >= 0 and < domain.height "
                           f"({d.height:g})")
    flat = 2.0 * s.resolution.coefh * s.resolution.dp + _piston_stroke(s)
    if pts[1][1] != 0.0 or pts[1][0] < flat:
        raise _invalid(key, shown,
                       f"the first segment must be flat (z = 0) for at least the piston's "
                       f"stroke + 2h = {flat:.4g} m, where the piston travels")
    if s.plate is not None:
        raise _invalid(key, shown,
                       "a sloping bed with a [plate] is not supported; remove one of them")


def scene_from_dict(data: Mapping[str, Any]) -> Scene:
    """Validate a TOML-like dict and build a Scene (missing keys take defaults)."""
    if not isinstance(data, Mapping):
        raise _type_error("scene", "a table", data)
    for key in data:
        if key not in _keys(Scene):
            raise _unknown(str(key), Scene, None)
    values: dict[str, Any] = {}
    for f in fields(Scene):
        if f.name not in data:
            continue
        cls = f.metadata.get("section")
        raw = data[f.name]
        values[f.name] = (
            _build(cls, f.name, raw) if cls else f.metadata["parse"](f.name, raw)
        )
    if (w := values.get("wavemaker")) and w.kind == "none":
        values["wavemaker"] = None
    return Scene(**values)  # (validated as it is made: Scene.__post_init__)


def scene_to_dict(scene: Scene) -> dict[str, Any]:
    """Plain dict of ``scene`` (lists for tuples, ``None`` sections omitted)."""
    out: dict[str, Any] = {}
    for f in fields(scene):
        value = getattr(scene, f.name)
        if f.metadata.get("section") is None:
            out[f.name] = value
        elif value is not None:
            out[f.name] = {k: _lists(v) for k, v in asdict(value).items()}
    return out


def _lists(value: Any) -> Any:
    """Tuples (nested too) as lists, for TOML."""
    return [_lists(v) for v in value] if isinstance(value, tuple) else value


def parse_value(text: str) -> Any:
    """An override's value as TOML reads it (a bare word stays a string)."""
    try:
        return tomllib.loads("v = " + text)["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_overrides(
    data: Mapping[str, Any], overrides: Sequence[str]
) -> dict[str, Any]:
    """Copy of ``data`` with ``section.key=value`` (or ``name=value``) applied."""
    out = copy.deepcopy(dict(data))
    sections = {
        f.name: f.metadata["section"] for f in fields(Scene) if "section" in f.metadata
    }
    for text in overrides:
        path, sep, value = text.partition("=")
        parts = path.strip().split(".")
        try:
            if not sep or not all(parts) or len(parts) > 2:
                raise SceneError("expected 'section.key=value' or 'name=value'")
            table, cls, section = out, Scene, None
            if len(parts) == 2:
                section = parts[0]
                if section not in sections:
                    raise _unknown(section, Scene, None)
                table, cls = out.setdefault(section, {}), sections[section]
                if not isinstance(table, dict):
                    raise _type_error(section, "a table", table)
            if parts[-1] not in _keys(cls):
                raise _unknown(".".join(parts), cls, section)
            table[parts[-1]] = parse_value(value.strip())
        except SceneError as err:
            raise SceneError(f"override {text!r}: {err}") from None
    return out


CASES = Path(__file__).resolve().parent / "cases"  # the scenes that come with sphwave


def load_scene(path: str | Path, overrides: Sequence[str] = ()) -> Scene:
    """Read a TOML scene file, apply ``overrides`` and validate. A path `cases/NAME.toml`
    that does not exist from here is the scene of that name that comes with sphwave (so the
    README's commands work from any folder after `pip install`)."""
    path = Path(path)
    if not path.exists() and path.parent == Path("cases") and (CASES / path.name).is_file():
        path = CASES / path.name
    try:
        with path.open("rb") as fh:
            data = tomllib.load(fh)
    except FileNotFoundError:
        shipped = ", ".join(f"cases/{p.name}" for p in sorted(CASES.glob("*.toml")))
        raise SceneError(f"{path}: scene file not found (the scenes that come with sphwave: "
                         f"{shipped})") from None
    except OSError as err:
        raise SceneError(f"{path}: cannot read scene file ({err})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise SceneError(f"{path}: invalid TOML ({err})") from None
    try:
        return scene_from_dict(apply_overrides(data, overrides))
    except SceneError as err:
        raise SceneError(f"{path}: {err}") from None


def write_resolved(scene: Scene, path: str | Path, header: Mapping[str, Any] = ()) -> None:
    """Atomically write ``scene`` with every default filled in as TOML, after `header`'s
    items as comment lines (provenance.py)."""
    path = Path(path)
    head = "".join(f"# {key}: {value}\n" for key, value in dict(header).items())
    text = head + tomli_w.dumps(scene_to_dict(scene))
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
