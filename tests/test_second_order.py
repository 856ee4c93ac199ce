"""theory/second_order.py against an independent solution of the second-order problem, the
closed forms it must reduce to, and a plain double loop over the components."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from conftest import wavenumber_by_bisection

from sphwave.analysis.wavetrain import second_order_crest
from sphwave.theory.second_order import elevation, transfer
from sphwave.theory.spectra import components

G = 9.81


def _bound_modes(mult: list[int], amps: list[float], phases: list[float], depth: float,
                 kappa: float) -> dict:
    """The second-order free surface's complex amplitude at each sum and difference
    wavenumber of components k_n = mult_n kappa, solved by brute force: the combined
    boundary condition phi2_tt + g phi2_z = Q and eta2 = -(phi2_t + P) / g at z = 0, with

        Q = -d/dt (|grad phi1|^2 / 2 + eta1 phi1_tz) + g (phi1_x eta1_x - eta1 phi1_zz),
        P = |grad phi1|^2 / 2 + eta1 phi1_tz,   eta1 = -phi1_t / g,

    from the exact linear potential, sampled at t = 0 over one period 2 pi / kappa, and
    split into wavenumbers by FFT; each mode exp(i (K x - Omega t)) of phi2 decays as
    cosh K(z + h) / cosh Kh, so phi2_tt + g phi2_z = (g K tanh Kh - Omega^2) phi2."""
    ks = np.array(mult, dtype=float) * kappa
    om = np.sqrt(G * ks * np.tanh(ks * depth))
    n = 256
    x = np.arange(n) * 2.0 * np.pi / kappa / n

    def phi(dt=0, dx=0, dz=0):  # d^(dt+dx+dz) phi1 / dt^dt dx^dx dz^dz at z = 0, t = 0
        out = np.zeros(n)
        for k, w, a, th in zip(ks, om, amps, phases, strict=True):
            dzf = (1.0, k * math.tanh(k * depth), k * k)[dz]
            out += (G * a / w * dzf * (-w) ** dt * k**dx
                    * np.sin(k * x + th + (dt + dx) * np.pi / 2.0))
        return out

    eta1, eta1_t, eta1_x = -phi(dt=1) / G, -phi(dt=2) / G, -phi(dt=1, dx=1) / G
    grad2 = phi(dx=1) ** 2 + phi(dz=1) ** 2
    grad2_t = 2.0 * (phi(dx=1) * phi(dx=1, dt=1) + phi(dz=1) * phi(dz=1, dt=1))
    q = (-(0.5 * grad2_t + eta1_t * phi(dt=1, dz=1) + eta1 * phi(dt=2, dz=1))
         + G * (phi(dx=1) * eta1_x - eta1 * phi(dz=2)))
    p = 0.5 * grad2 + eta1 * phi(dt=1, dz=1)
    qh, ph = np.fft.fft(q) * 2.0 / n, np.fft.fft(p) * 2.0 / n
    out = {}
    for i in range(len(ks)):
        for j in range(i, len(ks)):
            for sign in (1, -1):
                big_k, omega = mult[i] + sign * mult[j], om[i] + sign * om[j]
                if big_k == 0:
                    continue
                if big_k < 0:
                    big_k, omega = -big_k, -omega
                kk = big_k * kappa
                a2 = qh[big_k] / (G * kk * math.tanh(kk * depth) - omega**2)
                out[i, j, sign] = -(-1j * omega * a2 + ph[big_k]) / G
    return out


@pytest.mark.parametrize("mult, kappa", [([3, 5], 1.0), ([2, 7], 1.0), ([4], 3.0),
                                         ([1, 2], 0.8)])
def test_the_transfer_functions_solve_the_second_order_problem(mult, kappa):
    """In intermediate depth (kh from 0.24 to 3.6): the sum and difference waves of the
    formula equal a direct solution of the perturbation equations, to round-off."""
    depth = 0.3
    assert mult == sorted(mult)  # the difference mode's phase below takes k_j > k_i
    amps, phases = [0.01, 0.007][: len(mult)], [0.3, 1.1][: len(mult)]
    k = np.array(mult) * kappa
    b_plus, b_minus = transfer(k, depth)
    # elevation() reads both triangles: they must agree
    assert np.array_equal(b_plus, b_plus.T) and np.allclose(b_minus, b_minus.T, rtol=1e-14,
                                                            atol=0.0)
    for (i, j, sign), got in _bound_modes(mult, amps, phases, depth, kappa).items():
        if sign == 1:  # the double sum holds a pair twice, a component with itself once
            want = ((1 if i == j else 2) * amps[i] * amps[j] * b_plus[i, j]
                    * np.exp(1j * (phases[i] + phases[j])))
        else:  # the mode (k_j - k_i) x carries phase_j - phase_i
            want = 2 * amps[i] * amps[j] * b_minus[i, j] * np.exp(1j * (phases[j] - phases[i]))
        assert abs(got - want) < 1e-12 * abs(want)


def test_one_component_is_stokes_second_order():
    """B+_nn a^2 is Stokes' bound harmonic, a^2 k cosh kh (2 + cosh 2kh) / (4 sinh^3 kh)
    (Dean & Dalrymple 1991, Eq. 11.71), and a single wave's level is still (B-_nn = 0)."""
    depth = 0.3
    for kh in (0.3, 1.0, 2.5):
        k = kh / depth
        b_plus, b_minus = transfer(np.array([k]), depth)
        stokes = k * math.cosh(kh) * (2.0 + math.cosh(2.0 * kh)) / (4.0 * math.sinh(kh) ** 3)
        assert b_plus[0, 0] == pytest.approx(stokes, rel=1e-13)
        assert b_minus[0, 0] == 0.0


def test_deep_water_is_longuet_higgins():
    """kh -> infinity: B+ = (k_m + k_n) / 4 and B- = -|k_m - k_n| / 4 (Longuet-Higgins
    1963, unidirectional waves)."""
    k = np.array([4.0, 7.0, 11.0])
    b_plus, b_minus = transfer(k, depth=50.0)
    km, kn = k[:, None], k[None, :]
    assert np.allclose(b_plus, (km + kn) / 4.0, rtol=1e-12, atol=0.0)
    off = ~np.eye(3, dtype=bool)
    assert np.allclose(b_minus[off], (-np.abs(km - kn) / 4.0)[off], rtol=1e-12, atol=0.0)


def test_elevation_is_the_double_sum():
    """eta1 and eta2 against a plain loop over every pair of components."""
    rng = np.random.default_rng(7)
    depth, x = 0.3, 1.7
    omega = rng.uniform(2.0, 12.0, 6)
    a = rng.uniform(0.001, 0.01, 6)
    phase = rng.uniform(0.0, 2.0 * np.pi, 6)
    t = np.linspace(0.0, 3.0, 7)
    eta1, eta2 = elevation(a, omega, phase, depth, x, t, G)
    k = np.array([wavenumber_by_bisection(w, depth) for w in omega])
    b_plus, b_minus = transfer(k, depth)
    for it, ti in enumerate(t):
        psi = k * x - omega * ti + phase
        assert eta1[it] == pytest.approx(sum(a * np.cos(psi)), abs=1e-15)
        want = sum(a[m] * a[n] * (b_plus[m, n] * math.cos(psi[m] + psi[n])
                                  + b_minus[m, n] * math.cos(psi[m] - psi[n]))
                   for m in range(6) for n in range(6))
        assert eta2[it] == pytest.approx(want, rel=1e-12, abs=1e-16)



def test_a_one_component_group_crests_at_stokes_height():
    """A 'group' of one component crests at a + Stokes' a2, at the focus."""
    depth, period, crest = 0.3, 1.3, 0.02
    w = SimpleNamespace(crest=crest, period=period, gamma=3.3, components=1, focus_t=12.0,
                        focus_x=4.0)
    (f,), _ = components(period, 1)  # one component, at 2.5 fp (spectra.BAND)
    k = wavenumber_by_bisection(2.0 * math.pi * f, depth)
    kh = k * depth
    a2 = crest**2 * k * math.cosh(kh) * (2.0 + math.cosh(2.0 * kh)) / (4.0 * math.sinh(kh) ** 3)
    assert second_order_crest(w, depth, G, 4.0) == pytest.approx(crest + a2, rel=1e-9)


def test_the_focused_group_crests_at_the_focus_with_its_bound_waves():
    """cases/focused_group.toml's group: at the focus every component's phase is 0, so
    eta1 + eta2 there is A + sum_mn a_m a_n (B+_mn + B-_mn) (a plain double loop), and no
    time within a peak period has more; a group whose phases ran the other way would not
    focus (its largest eta1 + eta2 is about 0.74 A)."""
    from sphwave.theory.spectra import newwave

    depth, w = 0.3, SimpleNamespace(crest=0.03, period=1.3, gamma=3.3, components=32,
                                    focus_t=12.0, focus_x=4.0)
    f, a = newwave(w.crest, w.period, w.gamma, w.components)
    k = np.array([wavenumber_by_bisection(2.0 * math.pi * fi, depth) for fi in f])
    b_plus, b_minus = transfer(k, depth)
    want = w.crest + sum(a[m] * a[n] * (b_plus[m, n] + b_minus[m, n])
                         for m in range(len(a)) for n in range(len(a)))
    assert second_order_crest(w, depth, G, w.focus_x) == pytest.approx(want, rel=1e-9)
