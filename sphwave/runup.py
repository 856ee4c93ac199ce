"""Run-up: the highest water touching each solid face, a pure function of the fluid's
positions that the run (callbacks/gauges.py, /runup of timeseries.h5) and the VTU files
(`sphwave gauges --runup`) share.

A face is a polyline along a solid's surface, directed so that the fluid lies on its left
(`Face`; each boundary lists its own, `faces(piston_x)`). A fluid particle *touches* a face
when its centre lies on the fluid's side within one spacing dp of it: the first layer of
particles rests dp/2 from a solid's surface, and a particle is a cell dp wide, so a centre
within dp has its cell within dp/2 of the face. Each particle carries water up to the top
of its cell, z_b + dp/2; the face's water level is the highest of these among the particles
that touch it, and never above the face's own top:

    z_R = min(max over b touching (z_b + dp/2), max z of the face)     (NaN: none touches)

In still water the top row of particles stands at h - dp/2, so every wetted face reads h
exactly, at any resolution and on any slope (its particles touch the slope at the still
shoreline); a sheet one particle thick that reaches z_top reads z_top. Nothing depends on
how thick the water is: the earlier probe, the highest particle within 1.5 dp *vertically*
of a beach, read a film resting at the still shoreline as up to 1.5 dp of run-up
(docs/notebook.md, 2026-12-17); the perpendicular distance and the cell's top do not.
`x` is where the face reaches z_R, next to the particle that sets it (on a beach, the
shoreline).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from sphwave.polyline import nearest_on_polyline


class Face(NamedTuple):
    """A solid's surface as the fluid sees it: `name`, and `points` (k, 2), k >= 2, in the
    order that leaves the fluid on the left."""

    name: str
    points: np.ndarray


def face_levels(pos: np.ndarray, faces: list[Face], dp: float) -> tuple[np.ndarray, np.ndarray]:
    """(z, x): the water level z_R on each face and the x where the face reaches it, nearest
    the highest touching particle (of equally high ones, the furthest along the face: on a
    beach, the furthest up the slope); NaN for a face no particle touches. `pos` (n, 2)
    holds the fluid's centres."""
    z = np.full(len(faces), np.nan)
    x = np.full(len(faces), np.nan)
    for i, face in enumerate(faces):
        lo = face.points.min(axis=0) - dp  # only the particles in the face's box
        hi = face.points.max(axis=0) + dp
        near = pos[((pos >= lo) & (pos <= hi)).all(axis=1)]
        foot, k = nearest_on_polyline(near, face.points)
        seg = face.points[k + 1] - face.points[k]
        rel = near - face.points[k]
        left = seg[:, 0] * rel[:, 1] - seg[:, 1] * rel[:, 0] > 0.0
        touch = left & (np.hypot(*(near - foot).T) < dp)
        if not touch.any():
            continue
        level = near[touch, 1] + 0.5 * dp
        along = k[touch] + np.hypot(*(foot[touch] - face.points[k[touch]]).T)
        top = np.lexsort((along, level))[-1]  # the highest; of those, the furthest along
        z[i] = min(level[top], face.points[:, 1].max())
        x[i] = _crossing(face.points, z[i], foot[touch][top, 0])
    return z, x


def _crossing(points: np.ndarray, z: float, near_x: float) -> float:
    """The x where the polyline reaches height z, the crossing nearest near_x (near_x itself
    where no sloping segment spans z: a horizontal face)."""
    za, zb = points[:-1, 1], points[1:, 1]
    spans = (np.minimum(za, zb) <= z) & (z <= np.maximum(za, zb)) & (za != zb)
    if not spans.any():
        return near_x
    a, b = points[:-1][spans], points[1:][spans]
    xs = a[:, 0] + (z - a[:, 1]) / (b[:, 1] - a[:, 1]) * (b[:, 0] - a[:, 0])
    return float(xs[np.argmin(np.abs(xs - near_x))])
