"""Second-order bound waves of a sum of linear waves on constant depth h (one direction).

A linear sea eta1 = sum_n a_n cos(psi_n), psi_n = k_n x - omega_n t + theta_n, with
omega_n^2 = g k_n tanh(k_n h), carries at second order the bound (forced) waves

    eta2 = sum_m sum_n a_m a_n [B+_mn cos(psi_m + psi_n) + B-_mn cos(psi_m - psi_n)],

with the transfer functions of Sharma & Dean (1981) written as Dalzell (1999, Appl. Ocean
Res. 21, 105-111) and Forristall (2000, J. Phys. Oceanogr. 30, Eqs. 9-12) write them,
R_n = k_n tanh(k_n h) = omega_n^2 / g, s_n = sqrt(R_n), k+ = k_m + k_n, k- = |k_m - k_n|:

    B+_mn = 1/4 [(D+_mn - (k_m k_n - R_m R_n)) / (s_m s_n) + R_m + R_n],
    B-_mn = 1/4 [(D-_mn - (k_m k_n + R_m R_n)) / (s_m s_n) + R_m + R_n],
    D+_mn = [(s_m + s_n) (s_m (k_n^2 - R_n^2) + s_n (k_m^2 - R_m^2))
             + 2 (s_m + s_n)^2 (k_m k_n - R_m R_n)] / [(s_m + s_n)^2 - k+ tanh(k+ h)],
    D-_mn = [(s_m - s_n) (s_n (k_m^2 - R_m^2) - s_m (k_n^2 - R_n^2))
             + 2 (s_m - s_n)^2 (k_m k_n + R_m R_n)] / [(s_m - s_n)^2 - k- tanh(k- h)].

For m = n, B+_nn a^2 is Stokes' second harmonic, a^2 k cosh kh (2 + cosh 2kh) / (4 sinh^3
kh); in deep water B+ = (k_m + k_n) / 4 and B- = -|k_m - k_n| / 4 (Longuet-Higgins 1963).
B-_nn (0 / 0 in D-) is a constant level, taken as 0 here: a discrete sea repeats, and over
a repeat its mean level is the still level, which every other term leaves (each
oscillates). The choice is worth 1.2 % of the crest of cases/focused_group.toml: with each
B-_nn at its limit k_m -> k_n instead, 1.046 A against 1.058 A. tests/test_second_order.py
checks the formula against a direct solution of the second-order free-surface problem.
"""

from __future__ import annotations

import numpy as np

from sphwave.theory.linear import wavenumber


def transfer(k: np.ndarray, depth: float) -> tuple[np.ndarray, np.ndarray]:
    """(B+, B-) (1/m), the n x n matrices of the module's formula for wavenumbers k (1/m),
    with B-_nn = 0."""
    k = np.asarray(k, dtype=np.float64)
    r = k * np.tanh(k * depth)
    s = np.sqrt(r)
    km, kn = k[:, None], k[None, :]
    rm, rn = r[:, None], r[None, :]
    sm, sn = s[:, None], s[None, :]
    kk, rr = km * kn, rm * rn
    kp = km + kn
    d_plus = (((sm + sn) * (sm * (kn**2 - rn**2) + sn * (km**2 - rm**2))
               + 2.0 * (sm + sn) ** 2 * (kk - rr))
              / ((sm + sn) ** 2 - kp * np.tanh(kp * depth)))
    b_plus = 0.25 * ((d_plus - (kk - rr)) / (sm * sn) + rm + rn)
    km_ = np.abs(km - kn)
    same = km_ == 0.0
    den = np.where(same, 1.0, (sm - sn) ** 2 - km_ * np.tanh(km_ * depth))
    d_minus = (((sm - sn) * (sn * (km**2 - rm**2) - sm * (kn**2 - rn**2))
                + 2.0 * (sm - sn) ** 2 * (kk + rr)) / den)
    b_minus = np.where(same, 0.0, 0.25 * ((d_minus - (kk + rr)) / (sm * sn) + rm + rn))
    return b_plus, b_minus


def elevation(amplitude: np.ndarray, omega: np.ndarray, phase: np.ndarray, depth: float,
              x: float, t: np.ndarray, gravity: float = 9.81
              ) -> tuple[np.ndarray, np.ndarray]:
    """(eta1, eta2) (m) at x (m) for the times t (s) of the linear components
    a_n cos(k_n x - omega_n t + phase_n) and their bound waves (the module's formula)."""
    a = np.asarray(amplitude, dtype=np.float64)
    k = np.atleast_1d(wavenumber(np.asarray(omega, dtype=np.float64), depth, gravity))
    b_plus, b_minus = transfer(k, depth)
    t = np.atleast_1d(np.asarray(t, dtype=np.float64))
    # the complex amplitudes c_n(t) = a_n exp(i psi_n), one row per time
    c = a * np.exp(1j * (k * x - np.outer(t, omega) + phase))
    eta1 = c.real.sum(axis=1)
    # sum_mn a_m a_n B cos(psi_m +- psi_n) = Re(c^T B c) and Re(c^T B conj(c))
    plus = np.einsum("tm,mn,tn->t", c, b_plus, c).real
    minus = np.einsum("tm,mn,tn->t", c, b_minus, c.conj()).real
    return eta1, plus + minus
