"""A solitary wave running up a plane beach by the nonlinear shallow-water equations: a
reference for the SPH beach that is not SPH (docs/notebook.md, 2026-12-20).

    h_t + (h u)_x = 0,    (h u)_t + (h u^2 + g h^2 / 2)_x = -g h b_x  (- g n^2 |u| u / h^(1/3)),

on a bed b(x) flat to `toe` and rising at 1:cot_beta beyond it, with Manning's friction n
optional. Finite volumes: HLL fluxes (Harten, Lax & van Leer 1983) between states rebuilt
by Audusse et al.'s (2004, SIAM J. Sci. Comput. 25, 2050-2065) hydrostatic reconstruction,
which keeps a lake at rest and handles the wet-dry front; MUSCL slopes (minmod) of the depth,
the surface and the velocity; Heun's method in time at CFL 0.4; walls at both ends. The wave
starts as Boussinesq's sech^2 (theory/solitary.py) with u = c eta / (d + eta), its crest half
a wave length before the toe, as in Synolakis' (1987) benchmark; the equations have no
dispersion, so on the flat bed the wave steepens instead of keeping its shape.

Checked against Synolakis' non-breaking law (tests/test_shallow_water.py). For his breaking
waves on 1:19.85 the frictionless equations give about twice his measured run-up.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from sphwave.theory.solitary import first_order, first_order_celerity

DRY = 1e-6  # m: a cell this shallow has no velocity
WET = 1e-4  # m: the shoreline is the last cell at least this deep


class ShallowWaterRunup(NamedTuple):
    """The run's largest shoreline height over the still level, runup (m), at t_runup (s):
    the surface in the last cell at least WET deep, where the water meets the bed if the
    surface runs on flat from there (the bed at that cell's centre would read up to
    dx / cot_beta low);
    the surface's envelope (m above the still level) over the cells' centres x (m); and the
    shoreline's history: time, its x and its velocity (each (n_steps,))."""

    runup: float
    t_runup: float
    x: np.ndarray
    envelope: np.ndarray
    time: np.ndarray
    shore_x: np.ndarray
    shore_u: np.ndarray


def _minmod(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.where(a * b > 0.0, np.sign(a) * np.minimum(abs(a), abs(b)), 0.0)


def _slopes(q: np.ndarray) -> np.ndarray:
    padded = np.concatenate([[q[0]], q, [q[-1]]])
    return _minmod(padded[1:-1] - padded[:-2], padded[2:] - padded[1:-1])


def _hll(hl, ul, hr, ur, g):
    """HLL fluxes of mass and momentum between left and right states."""
    cl, cr = np.sqrt(g * hl), np.sqrt(g * hr)
    sl = np.minimum(ul - cl, ur - cr)
    sr = np.maximum(ul + cl, ur + cr)
    fl = (hl * ul, hl * ul * ul + 0.5 * g * hl * hl)
    fr = (hr * ur, hr * ur * ur + 0.5 * g * hr * hr)
    span = np.where(sr - sl > 1e-12, sr - sl, 1.0)
    out = []
    for a, b, jump in zip(fl, fr, (hr - hl, hr * ur - hl * ul), strict=True):
        mid = (sr * a - sl * b + sl * sr * jump) / span
        flux = np.where(sl >= 0.0, a, np.where(sr <= 0.0, b, mid))
        out.append(np.where(hl + hr > 0.0, flux, 0.0))
    return out


def _rates(h, hu, bed, dx, g):
    """(dh/dt, d(hu)/dt, the largest wave speed) of the semi-discrete scheme."""
    u = np.where(h > DRY, hu / np.maximum(h, DRY), 0.0)
    sh, su, sz = _slopes(h), _slopes(u), _slopes(h + bed)
    h_r, h_l = np.maximum(h + 0.5 * sh, 0.0), np.maximum(h - 0.5 * sh, 0.0)  # right/left face
    b_r, b_l = h + bed + 0.5 * sz - h_r, h + bed - 0.5 * sz - h_l
    u_r, u_l = u + 0.5 * su, u - 0.5 * su
    # interior face i+1/2: cell i's right state against cell i+1's left state, both
    # rebuilt over the higher of the two beds (hydrostatic reconstruction)
    top = np.maximum(b_r[:-1], b_l[1:])
    hl = np.maximum(0.0, h_r[:-1] + b_r[:-1] - top)
    hr = np.maximum(0.0, h_l[1:] + b_l[1:] - top)
    f_mass, f_mom = _hll(hl, u_r[:-1], hr, u_l[1:], g)
    mass = np.concatenate([[0.0], f_mass, [0.0]])  # walls at both ends
    mom = np.concatenate([[0.5 * g * h_l[0] ** 2], f_mom, [0.5 * g * h_r[-1] ** 2]])
    # each face's pressure correction for the rebuilt depth, and the cell's own bed slope
    right = 0.5 * g * (np.concatenate([hl, [h_r[-1]]]) ** 2 - h_r**2)
    left = 0.5 * g * (np.concatenate([[h_l[0]], hr]) ** 2 - h_l**2)
    slope = 0.5 * g * (h_r + h_l) * (b_r - b_l)
    dh = -(mass[1:] - mass[:-1]) / dx
    dhu = (-(mom[1:] - mom[:-1]) + right - left - slope) / dx
    return dh, dhu, float(np.max(np.abs(u) + np.sqrt(g * h)))


def solitary_runup(height: float, depth: float, cot_beta: float, toe: float, t_end: float,
                   dx: float = 0.005, manning: float = 0.0, gravity: float = 9.81,
                   cfl: float = 0.4) -> ShallowWaterRunup:
    """A solitary wave of `height` in `depth` running up the slope 1:`cot_beta` that starts
    at x = `toe` (m), to `t_end` (s) after the start, on cells `dx` wide; `manning`: n
    (s/m^(1/3)), 0 for none. The bed runs on up the slope until it stands a depth above the
    still level, so the shoreline never reaches the end."""
    # half the wave's length: from its crest to where it is H / 20 (Synolakis 1987)
    half = depth / math.sqrt(3.0 * height / (4.0 * depth)) * math.acosh(math.sqrt(20.0))
    if toe < 2.0 * half:
        raise ValueError(f"toe = {toe} m: the wave needs {2.0 * half:.2f} m of flat bed")
    end = toe + 2.0 * depth * cot_beta
    x = np.arange(0.5 * dx, end, dx)
    bed = np.where(x < toe, 0.0, (x - toe) / cot_beta)
    eta = first_order(x - (toe - half), height, depth)
    h = np.maximum(depth + eta - bed, 0.0)
    c = first_order_celerity(height, depth, gravity)
    hu = np.where(h > 0.0, h * c * eta / (depth + eta), 0.0)
    t, best, t_best = 0.0, -math.inf, 0.0
    envelope = np.where(h > WET, eta, -math.inf)
    times, shore_x, shore_u = [], [], []
    while t < t_end:
        dh1, dhu1, speed = _rates(h, hu, bed, dx, gravity)
        dt = cfl * dx / max(speed, 1e-9)
        h1 = np.maximum(h + dt * dh1, 0.0)
        hu1 = np.where(h1 > DRY, hu + dt * dhu1, 0.0)
        dh2, dhu2, _ = _rates(h1, hu1, bed, dx, gravity)
        h = np.maximum(0.5 * (h + h1 + dt * dh2), 0.0)
        hu = np.where(h > DRY, 0.5 * (hu + hu1 + dt * dhu2), 0.0)
        if manning > 0.0:  # implicit in time, so that thin water cannot reverse
            deep = np.maximum(h, DRY)  # |u| / h^(4/3) = |hu| / h^(7/3)
            hu = hu / (1.0 + dt * gravity * manning**2 * np.abs(hu) / deep ** (7 / 3))
        t += dt
        wet = h > WET
        envelope = np.maximum(envelope, np.where(wet, h + bed - depth, -math.inf))
        last = int(np.flatnonzero(wet)[-1])
        times.append(t)
        shore_x.append(x[last])
        shore_u.append(hu[last] / max(h[last], DRY))
        level = h[last] + bed[last] - depth  # the surface at the shoreline's cell
        if level > best:
            best, t_best = level, t
    return ShallowWaterRunup(best, t_best, x, envelope, np.array(times), np.array(shore_x),
                             np.array(shore_u))
