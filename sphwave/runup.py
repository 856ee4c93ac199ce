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

The *contact* reading is the highest point of the face within dp/2, along the face, of a
touching particle's foot (its nearest point on the face): the face's height where the
water's cells reach it,

    z_C = max over b touching, over |s - s_b| <= dp/2, of z_face(s)   (s: arc length),

the water's edge. On a vertical face it is z_R (the foot of a particle is at its own height);
on a sloping face it is lower by the thickness of the water at its edge (on the 1:19.85
beach 1.0-1.3 dp at a swash tip: docs/method.md, Run-up). In still water on a slope z_C
stands up to 1.5 dp under h (0.48-0.50 dp on the beach case's lattices), the wedge thinner than
one particle beyond the last one not being represented. So
z_R is an upper and z_C a lower reading of where water meets a slope, and they close in as
dp shrinks.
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


class Readings(NamedTuple):
    """Each face's water level z and where the face reaches it, x, and its contact reading
    contact_z at contact_x (the module docstring); NaN for a face no particle touches."""

    z: np.ndarray
    x: np.ndarray
    contact_z: np.ndarray
    contact_x: np.ndarray


def face_readings(pos: np.ndarray, faces: list[Face], dp: float) -> Readings:
    """Both readings of each face (`Readings`). z_R's x is the face's point at that height
    nearest the highest touching particle (of equally high ones, the furthest along the face:
    on a beach, the furthest up the slope); the contact's x is where the face reaches
    contact_z, of equal ones the furthest along. `pos` (n, 2) holds the fluid's centres."""
    out = Readings(*(np.full(len(faces), np.nan) for _ in range(4)))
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
        arc = _arc_lengths(face.points)
        along = arc[k[touch]] + np.hypot(*(foot[touch] - face.points[k[touch]]).T)
        level = near[touch, 1] + 0.5 * dp
        top = np.lexsort((along, level))[-1]  # the highest; of those, the furthest along
        out.z[i] = min(level[top], face.points[:, 1].max())
        out.x[i] = _crossing(face.points, out.z[i], foot[touch][top, 0])
        out.contact_z[i], out.contact_x[i] = _highest_within(face.points, arc, along, 0.5 * dp)
    return out


def _arc_lengths(points: np.ndarray) -> np.ndarray:
    """The arc length from the first vertex to each vertex."""
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])


def _highest_within(points: np.ndarray, arc: np.ndarray, along: np.ndarray,
                    reach: float) -> tuple[float, float]:
    """(z, x) of the highest point of the polyline within `reach` of any of the arc lengths
    `along` (of equally high ones, the furthest along). Its height is linear between
    vertices, so the highest point of each window is one of its two ends or a vertex inside
    it."""
    ends = np.clip(np.concatenate([along - reach, along + reach]), 0.0, arc[-1])
    inside = ((arc[None, :] >= along[:, None] - reach)
              & (arc[None, :] <= along[:, None] + reach)).any(axis=0)
    s = np.concatenate([ends, arc[inside]])
    z = np.interp(s, arc, points[:, 1])
    best = np.lexsort((s, z))[-1]
    return float(z[best]), float(np.interp(s[best], arc, points[:, 0]))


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
