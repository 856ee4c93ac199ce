"""Wave-train analysis (analysis/waves.py) on synthetic records whose answers are known."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sphwave.analysis.waves import (
    harmonics,
    hm0_tp,
    mansard_funke,
    spectrum,
    zero_crossing_waves,
)
from sphwave.theory.linear import wavenumber
from sphwave.theory.spectra import jonswap, random_sea

G = 9.81


def test_zero_crossings_of_a_sine():
    """A sine of amplitude a, period T sampled 100 times a period: every wave is 2a high to
    the sampling's (1 - cos(pi / 100)) a and T long to rounding."""
    a, period = 0.03, 1.3
    t = np.arange(0.0, 20 * period, period / 100)
    waves = zero_crossing_waves(t, a * np.sin(2 * np.pi * t / period + 0.3))
    assert len(waves.height) == 19
    np.testing.assert_allclose(waves.height, 2 * a, rtol=1 - math.cos(math.pi / 100))
    np.testing.assert_allclose(waves.period, period, rtol=1e-9)


def test_harmonics_of_a_stokes_like_record():
    omega = 2 * np.pi / 1.2
    t = np.linspace(0.0, 24.0, 2401)
    eta = 0.003 + 0.03 * np.cos(omega * t + 0.4) + 0.004 * np.sin(2 * omega * t - 1.0)
    np.testing.assert_allclose(harmonics(t, eta, omega), [0.03, 0.004], rtol=1e-10)


def test_mansard_funke_recovers_incident_amplitude_and_kr():
    """Three gauges, an incident and a reflected wave at FFT frequencies (whole periods in
    the record) with Kr = 0.3 and any phase: the fit returns them to 1e-6."""
    h, dt, n = 0.3, 0.01, 4000  # 40 s
    f = np.array([25, 30, 34]) / (n * dt)  # 0.625, 0.75, 0.85 Hz
    ai = np.array([0.02, 0.03, 0.01])
    kr = 0.3
    x = np.array([3.0, 3.21, 3.55])
    t = dt * np.arange(n)
    k = wavenumber(2 * np.pi * f, h, G)
    etas = [sum(ai[j] * np.cos(2 * np.pi * f[j] * t - k[j] * xp + 0.7)
                + kr * ai[j] * np.cos(2 * np.pi * f[j] * t + k[j] * xp - 1.9)
                for j in range(3)) for xp in x]
    r = mansard_funke(t, np.array(etas), x, h, band=(0.5, 1.0))
    assert r.kr == pytest.approx(kr, abs=1e-6)
    on = [np.argmin(abs(r.f - fj)) for fj in f]
    np.testing.assert_allclose(abs(r.incident[on]), ai, atol=1e-6)
    np.testing.assert_allclose(abs(r.reflected[on]), kr * ai, atol=1e-6)
    off = np.setdiff1d(np.arange(len(r.f)), on)
    assert abs(r.incident[off]).max() < 1e-9


def test_spectrum_of_a_synthetic_sea_gives_its_hm0_and_tp():
    """A 512-component JONSWAP sea of Hm0 = 0.05 m, Tp = 1.5 s over 1,200 s (800 peak
    periods): Welch's estimate of Hm0 within 3 % (a random sea's m0 over that record scatters
    by about 1 / sqrt(bandwidth x duration) ~ 2 %) and the weighted peak within a frequency
    bin of the true spectrum's (which lies 0.9 % above fp: JONSWAP is skewed to high f)."""
    hm0, tp = 0.05, 1.5
    f, amp, phase = random_sea(hm0, tp, 3.3, 512, seed=11)
    t = np.arange(0.0, 1200.0, 0.05)
    eta = (amp[:, None] * np.cos(2 * np.pi * f[:, None] * t + phase[:, None])).sum(axis=0)
    fs, s = spectrum(t, eta, segments=16)
    h, peak = hm0_tp(fs, s)
    band = np.linspace(f[0], f[-1], 10001)
    expected = 4 * math.sqrt(np.trapezoid(jonswap(band, hm0, tp), band))
    assert h == pytest.approx(expected, rel=0.03)
    fine = np.linspace(0.2, 3.0, 100_001)
    true_peak = hm0_tp(fine, jonswap(fine, hm0, tp))[1]
    assert abs(1 / peak - 1 / true_peak) <= fs[1]
    assert peak == pytest.approx(tp, rel=0.02)


def test_single_frequency_split_of_a_partial_standing_wave():
    """An incident wave and its reflection at one frequency, sampled over a window that is
    not a whole number of periods: the least-squares amplitudes give both to 1e-9."""
    from sphwave.analysis.waves import complex_amplitude, split

    h, omega = 0.3, 2 * np.pi / 1.26
    k = wavenumber(omega, h, G)
    x = np.array([4.0, 4.19, 4.47])
    t = np.linspace(3.1, 17.77, 3000)
    b = np.array([complex_amplitude(t, 0.03 * np.cos(omega * t - k * xp + 0.2)
                                    + 0.012 * np.cos(omega * t + k * xp + 1.1), omega)
                  for xp in x])
    zi, zr = split(b, x - x[0], k)
    assert abs(zi) == pytest.approx(0.03, abs=1e-9)
    assert abs(zr) == pytest.approx(0.012, abs=1e-9)
    assert zi == pytest.approx(0.03 * np.exp(1j * (0.2 - k * x[0])), abs=1e-9)  # at x1
