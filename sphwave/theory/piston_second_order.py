"""The second-order stroke of a piston making a regular wave with no free second harmonic, in
the full theory that keeps the first-order evanescent modes (Schaffer 1996, Ocean Eng. 23,
47-88), solved by projecting the paddle condition onto the free 2 omega wave.

First order (Biesel's modes). A stroke X1 = Re[X e^{i w t}] drives

    phi1 = Re[sum_j c_j cosh k_j (z + h) e^{i (w t - k_j x)}],

k_0 the progressive root of w^2 = g k tanh kh, k_j = -i kappa_j (j >= 1) the evanescent ones
(w^2 = -g kappa tan kappa h, kappa h in ((j - 1/2) pi, j pi)); phi1_x = X1_t on the paddle,
projected on the modes (orthogonal over the depth, norms N(k) = (2 kh + sinh 2kh) / (4 k)):
c_j = -w X sinh(k_j h) / (k_j^2 N(k_j)).

Second order, at 2 w. The bound part answers the free-surface condition

    phi2_tt + g phi2_z = -d/dt |grad phi1|^2 + (1/g) phi1_t d/dz (phi1_tt + g phi1_z)   (z = 0)

pair of modes by pair: B_ab cosh K_ab (z + h) e^{i (2 w t - K_ab x)}, K_ab = k_a + k_b. The
free part, the 2 w modes, takes what is left of the paddle condition, phi2_x = X2_t - X1
phi1_xx - (bound)_x at x = 0; projected on the progressive 2 w mode cosh K (z + h),

    -i K C N(K) = 2 i w X2 sinh(Kh) / K + R,   R = the projection of -X1 phi1_xx - (bound)_x,

so a first-order piston (X2 = 0) makes a free wave of amplitude 2 w |C| cosh(Kh) / g, and
X2 = -R K / (2 i w sinh Kh) cancels it. The evanescent sums converge as 1 / (modes): at
kh = 1 the free wave is within 0.2 % of its limit with 200 modes.

Madsen's (1971) stroke (theory/linear.py) balances the flux over the depth with the
progressive modes alone: it agrees in shallow water and falls behind as kh grows (at kh = 1
it is 0.28 of this one, with the same sign).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from sphwave.theory.linear import piston_transfer, wavenumber

MODES = 200  # evanescent modes kept


def evanescent_wavenumbers(omega: float, depth: float, gravity: float, modes: int
                           ) -> np.ndarray:
    """kappa_j (1/m), j = 1..modes, the roots of omega^2 = -g kappa tan(kappa h)."""
    def f(kappa: float) -> float:
        return omega**2 + gravity * kappa * math.tan(kappa * depth)

    eps = 1e-12
    return np.array([brentq(f, (j - 0.5) * math.pi / depth * (1 + eps),
                            j * math.pi / depth * (1 - eps), xtol=1e-14, rtol=1e-15)
                     for j in range(1, modes + 1)])


def _sinh_over(x: np.ndarray, depth: float) -> np.ndarray:
    """sinh(x h) / x, with h at x = 0."""
    x = np.asarray(x, dtype=complex)
    small = np.abs(x * depth) < 1e-10
    return np.where(small, depth, np.sinh(x * depth) / np.where(small, 1.0, x))


def _cosh_products(p: np.ndarray, q: complex, depth: float) -> np.ndarray:
    """The integrals of cosh p (z + h) cosh q (z + h) over -h < z < 0."""
    return 0.5 * (_sinh_over(p + q, depth) + _sinh_over(p - q, depth))


def _norm(k: complex | np.ndarray, depth: float) -> complex | np.ndarray:
    return (2.0 * k * depth + np.sinh(2.0 * k * depth)) / (4.0 * k)


def _free_wave_forcing(height: float, period: float, depth: float, gravity: float,
                       modes: int) -> tuple[complex, float, float]:
    """(R, K, omega) of the module's projection for X1 = S/2 sin(omega t), S = H / m1."""
    omega = 2.0 * math.pi / period
    k0 = wavenumber(omega, depth, gravity)
    stroke = -0.5j * height / piston_transfer(k0 * depth)  # X: Re[X e^{iwt}] = S/2 sin(wt)
    k = np.concatenate(([k0 + 0j], -1j * evanescent_wavenumbers(omega, depth, gravity, modes)))
    c = -omega * stroke * np.sinh(k * depth) / (k**2 * _norm(k, depth))
    ch, sh = np.cosh(k * depth), np.sinh(k * depth)
    u, w = -1j * k * c * ch, k * c * sh  # the velocities at the still surface
    phi_t = 1j * omega * c * ch
    lift = c * k * (gravity * k * ch - omega**2 * sh)  # d/dz (phi_tt + g phi_z)
    two_w = 2.0 * omega
    kab = k[:, None] + k[None, :]
    forcing = (-1j * two_w * 0.5 * (u[:, None] * u[None, :] + w[:, None] * w[None, :])
               + 0.5 * phi_t[:, None] * lift[None, :] / gravity)
    bound = forcing / (gravity * kab * np.sinh(kab * depth) - two_w**2 * np.cosh(kab * depth))
    big_k = wavenumber(two_w, depth, gravity)
    from_bound = np.sum(1j * kab * bound * _cosh_products(kab.ravel(), big_k, depth)
                        .reshape(kab.shape))
    from_paddle = np.sum(0.5 * stroke * k**2 * c * _cosh_products(k, big_k, depth))
    return from_bound + from_paddle, big_k, omega


def free_second_harmonic(height: float, period: float, depth: float, gravity: float = 9.81,
                         modes: int = MODES) -> float:
    """The amplitude (m) of the free 2 omega wave a first-order piston makes (the module's
    projection with X2 = 0)."""
    r, big_k, omega = _free_wave_forcing(height, period, depth, gravity, modes)
    c = r / (-1j * big_k * _norm(big_k, depth))
    return float(2.0 * omega * abs(c) * math.cosh(big_k * depth) / gravity)


def second_order_stroke(height: float, period: float, depth: float, gravity: float = 9.81,
                        modes: int = MODES) -> tuple[float, float]:
    """(e, phi): the stroke X2 = e sin(2 omega t + phi) (m, rad) that, added to X1 = S/2
    sin(omega t), cancels the free second harmonic (the module's projection)."""
    r, big_k, omega = _free_wave_forcing(height, period, depth, gravity, modes)
    x2 = -r * big_k / (2j * omega * math.sinh(big_k * depth))  # X2 = Re[x2 e^{2iwt}]
    # Re[x2 e^{i a}] = Re(x2) cos a - Im(x2) sin a = e sin(a + phi)
    return float(abs(x2)), float(math.atan2(x2.real, -x2.imag))
