"""Linear wave theory, spectra and the harmonic paddles, against published values and
formulas written here independently."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sphwave.theory.linear import (
    madsen_amplitude,
    piston_transfer,
    stokes_second_harmonic,
    wavelength,
    wavenumber,
)
from sphwave.theory.spectra import BAND, jonswap, newwave, random_sea
from sphwave.wavemakers import WavemakerError
from sphwave.wavemakers.harmonic import focused_piston, irregular_piston, regular_piston

G = 9.81


@pytest.mark.parametrize("h_l0, h_l", [(0.05, 0.09416), (0.1, 0.1410), (0.5, 0.5018)])
def test_dispersion_against_the_published_table(h_l0, h_l):
    """h / L for h / L0 from the linear-theory table (Wiegel 1954; Dean & Dalrymple 1991,
    Appendix C), printed to four significant digits: one unit of the last one is the
    tolerance (the printed tables, made with older arithmetic, differ among themselves by
    that much)."""
    l0 = 10.0
    period = math.sqrt(2.0 * math.pi * l0 / G)  # L0 = g T^2 / (2 pi)
    depth = h_l0 * l0
    last = 10.0 ** (math.floor(math.log10(h_l)) - 3)
    assert depth / wavelength(period, depth, G) == pytest.approx(h_l, abs=last)


def test_dispersion_solves_its_equation_over_six_decades_of_kh():
    omega = np.logspace(-2, 2, 40)
    k = wavenumber(omega, 0.5, G)
    np.testing.assert_allclose(G * k * np.tanh(k * 0.5), omega**2, rtol=1e-13)


def test_piston_transfer_in_its_other_form_and_limits():
    """Dean & Dalrymple (1991) Eq. 6.24 written as 2 sinh^2 kh / (sinh kh cosh kh + kh);
    shallow water H / S -> kh, deep water -> 2."""
    kh = np.array([0.1, 0.5, 1.0, 2.0, 3.0])
    other = 2 * np.sinh(kh) ** 2 / (np.sinh(kh) * np.cosh(kh) + kh)
    np.testing.assert_allclose(piston_transfer(kh), other, rtol=1e-13)
    assert piston_transfer(1e-3) == pytest.approx(1e-3, rel=1e-5)
    assert piston_transfer(20.0) == pytest.approx(2.0, rel=1e-12)


def test_madsen_term_against_an_independent_formula():
    """Madsen (1971) as Altomare et al. (2017) Eq. 5 prints it, with exponentials for the
    hyperbolic functions and m1 in its sinh^2 form."""
    big, h, period = 0.06, 0.3, 1.26
    k = wavenumber(2 * math.pi / period, h, G)
    x = k * h
    sh, ch = (math.exp(x) - math.exp(-x)) / 2, (math.exp(x) + math.exp(-x)) / 2
    m1 = 2 * sh**2 / (sh * ch + x)
    expected = big**2 / (32 * h) * (3 * ch / sh**3 - 2 / m1)
    assert madsen_amplitude(big, h, k) == pytest.approx(expected, rel=1e-13)
    # and Stokes' bound harmonic: H^2 k / 16 cosh kh (2 + cosh 2kh) / sinh^3 kh
    ch2 = (math.exp(2 * x) + math.exp(-2 * x)) / 2
    assert stokes_second_harmonic(big, h, k) == pytest.approx(
        big**2 * k / 16 * ch * (2 + ch2) / sh**3, rel=1e-13)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 7.0])
def test_jonswap_integrates_to_hm0_squared_over_16(gamma):
    """By the trapezoidal rule on a fine grid (not the quadrature that sets alpha): within
    1e-5, the grid's error on the sharp peak."""
    hm0, tp = 0.05, 1.5
    f = np.linspace(1e-3, 40.0, 400_001)
    assert np.trapezoid(jonswap(f, hm0, tp, gamma), f) == pytest.approx(hm0**2 / 16, rel=1e-5)


def test_gamma_one_is_pierson_moskowitz():
    """PM in Hm0 and fp: S = 5/16 Hm0^2 fp^4 f^-5 exp(-5/4 (fp/f)^4)."""
    hm0, tp = 0.05, 1.5
    f = np.linspace(0.2, 5.0, 50)
    fp = 1 / tp
    pm = 5 / 16 * hm0**2 * fp**4 * f**-5 * np.exp(-1.25 * (fp / f) ** 4)
    np.testing.assert_allclose(jonswap(f, hm0, tp, 1.0), pm, rtol=1e-9)


def test_a_seed_gives_the_same_paddle_bit_for_bit():
    args = (0.04, 1.5, 0.3, G, 3.3, 64)
    a = irregular_piston(*args, seed=7, duration=30.0)
    b = irregular_piston(*args, seed=7, duration=30.0)
    c = irregular_piston(*args, seed=8, duration=30.0)
    t = np.linspace(0.0, 30.0, 3001)
    xa = np.array([a.position(s) for s in t])
    assert np.array_equal(xa, [b.position(s) for s in t])
    assert not np.allclose(xa, [c.position(s) for s in t])


def test_random_sea_components_carry_the_band_variance():
    f, amp, phase = random_sea(0.05, 1.5, 3.3, 256, seed=3)
    df = f[1] - f[0]
    assert f.min() >= BAND[0] / 1.5 - df and f.max() <= BAND[1] / 1.5 + df
    np.testing.assert_allclose(f / df, np.round(f / df), atol=1e-9)  # it repeats after 1/df
    band = np.linspace(f[0] - df / 2, f[-1] + df / 2, 100_001)
    assert np.sum(amp**2 / 2) == pytest.approx(
        np.trapezoid(jonswap(band, 0.05, 1.5), band), rel=1e-4)  # midpoint vs trapezoid
    assert ((0 <= phase) & (phase < 2 * np.pi)).all()


def test_focused_components_meet_at_the_focus():
    """The linear waves the paddle makes, sum m1 e_i cos(omega_i t - k_i x + phi_i), add up
    to the crest at (x_f, t_f) and nowhere higher along the flume at that time."""
    crest, tp, h, xf, tf = 0.02, 1.5, 0.3, 4.0, 12.0
    p = focused_piston(crest, tp, h, G, 3.3, 64, xf, tf)
    w, e, ph = (np.array(v) for v in (p.omega, p.amplitude, p.phase))
    k = wavenumber(w, h, G)
    a = piston_transfer(k * h) * e

    def eta(x, t):
        return np.sum(a * np.cos(w * t - k * x + ph))

    assert eta(xf, tf) == pytest.approx(crest, rel=1e-12)
    assert a.sum() == pytest.approx(crest, rel=1e-12)
    assert max(eta(x, tf) for x in np.linspace(0.5, 8.0, 76) if abs(x - xf) > 0.05) < crest
    f, amps = newwave(crest, tp, 3.3, 64)
    np.testing.assert_allclose(a, amps, rtol=1e-12)


def test_regular_paddle_ramps_from_rest_and_velocity_is_dx_dt():
    p = regular_piston(0.06, 1.26, 0.3, G, order=2)
    assert p.position(0.0) == 0.0 and p.velocity(0.0) == 0.0
    for t in (0.3, 1.1, 2.6, 5.0, 9.3):
        fd = (p.position(t + 1e-6) - p.position(t - 1e-6)) / 2e-6
        assert p.velocity(t) == pytest.approx(fd, rel=1e-6, abs=1e-9)
    # after the ramp: S0 / 2 = H / (2 m1), and it moves behind x = 0 as far as forward
    k = wavenumber(2 * math.pi / 1.26, 0.3, G)
    half = 0.06 / (2 * piston_transfer(k * 0.3))
    ts = np.linspace(10.0, 11.26, 2001)
    first = regular_piston(0.06, 1.26, 0.3, G, order=1)
    x1 = np.array([first.position(s) for s in ts])
    assert x1.max() == pytest.approx(half, rel=1e-5)
    assert p.back > 0.9 * half and p.stroke > 0.9 * half


def test_irregular_paddle_rests_after_its_duration():
    p = irregular_piston(0.04, 1.5, 0.3, G, 3.3, 32, 1, duration=20.0)
    assert p.position(20.0) == 0.0 and p.position(25.0) == 0.0 and p.velocity(20.5) == 0.0
    assert p.position(10.0) != 0.0


@pytest.mark.parametrize("call, key", [
    (lambda: regular_piston(0.2, 1.0, 0.3, G), "wavemaker.height"),  # beyond Miche
    (lambda: regular_piston(0.06, 6.0, 0.3, G, order=2), "wavemaker.period"),  # Ursell
    (lambda: regular_piston(0.06, 1.2, 0.3, G, order=3), "wavemaker.order"),
    (lambda: irregular_piston(0.04, 1.5, 0.3, G, 3.3, 32, 1, duration=5.0),
     "wavemaker.duration"),
    (lambda: focused_piston(0.02, 1.5, 0.3, G, 3.3, 32, 4.0, 3.0), "wavemaker.focus_t"),
])
def test_what_the_paddle_cannot_make_is_refused(call, key):
    with pytest.raises(WavemakerError, match=key.replace(".", r"\.")):
        call()
