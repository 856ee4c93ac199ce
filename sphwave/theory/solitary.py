"""Solitary-wave theory on still-water depth h with crest height H (eps = H/h).

First order (Boussinesq; seed Eq. 14):  eta = H sech^2(k (x - c t)),
    k = sqrt(3H / (4 h^3)),  c = sqrt(g (h + H)).
Third order (Grimshaw 1971, as written by Fenton 1972), s = sech(a X / h), q = tanh(a X / h):
    eta / h = eps s^2 - 3/4 eps^2 s^2 q^2 + eps^3 (5/8 s^2 q^2 - 101/80 s^4 q^2),
    a = sqrt(3 eps / 4) (1 - 5/8 eps + 71/128 eps^2),
    c / sqrt(g h) = 1 + eps/2 - 3/20 eps^2 + 3/56 eps^3.
"""

from __future__ import annotations

import math

import numpy as np


def first_order_k(height: float, depth: float) -> float:
    return math.sqrt(3.0 * height / (4.0 * depth**3))


def first_order_celerity(height: float, depth: float, gravity: float = 9.81) -> float:
    return math.sqrt(gravity * (depth + height))


def first_order(xi: np.ndarray, height: float, depth: float) -> np.ndarray:
    """eta at distance xi = x - c t from the crest (m)."""
    k = first_order_k(height, depth)
    return height / np.cosh(k * np.asarray(xi)) ** 2


def grimshaw_celerity(height: float, depth: float, gravity: float = 9.81) -> float:
    e = height / depth
    return math.sqrt(gravity * depth) * (1.0 + e / 2 - 3.0 / 20 * e**2 + 3.0 / 56 * e**3)


def grimshaw_k(height: float, depth: float) -> float:
    """a / h (1/m): the third-order wave's sech argument per metre."""
    e = height / depth
    return math.sqrt(0.75 * e) * (1.0 - 5.0 / 8 * e + 71.0 / 128 * e**2) / depth


def grimshaw(xi: np.ndarray, height: float, depth: float) -> np.ndarray:
    """Third-order eta at distance xi from the crest (m)."""
    e = height / depth
    arg = grimshaw_k(height, depth) * np.asarray(xi)
    s2 = 1.0 / np.cosh(arg) ** 2
    q2 = np.tanh(arg) ** 2
    return depth * (e * s2 - 0.75 * e**2 * s2 * q2
                    + e**3 * (5.0 / 8 * s2 * q2 - 101.0 / 80 * s2 * s2 * q2))


def su_mirie_runup(height: float, depth: float) -> float:
    """The highest water at a vertical wall that reflects the wave, over the still level
    (m): Su & Mirie's (1980, J. Fluid Mech. 98, 509-525) third-order head-on collision,
    R / h = 2 eps + eps^2 / 2 + 3 eps^3 / 4 (Chan & Street's 1970 experiments within about
    2 % up to eps = 0.65)."""
    e = height / depth
    return depth * (2.0 * e + 0.5 * e**2 + 0.75 * e**3)


def synolakis_runup(height: float, depth: float, cot_beta: float) -> float:
    """Run-up on a plane beach of slope 1 : cot_beta of a wave that does not break (m),
    Synolakis (1987, J. Fluid Mech. 185, 523-545): R / d = 2.831 sqrt(cot beta) (H/d)^(5/4)
    (on 1:19.85 it holds below H/d = 0.044, where the waves begin to break)."""
    return depth * 2.831 * math.sqrt(cot_beta) * (height / depth) ** 1.25


def synolakis_breaking_runup(height: float, depth: float) -> float:
    """Synolakis' (1987) fit to his breaking waves on 1:19.85 (m): R / d = 1.109 (H/d)^0.582."""
    return depth * 1.109 * (height / depth) ** 0.582
