"""Wave-train statistics of surface records: zero-crossing waves, spectra, harmonics and
the separation of incident and reflected waves. Pure functions of (t, eta) arrays.

- Zero down-crossing analysis (IAHR 1989 list of sea-state parameters): a wave runs from
  one down-crossing of the mean level to the next, its height H is its highest minus its
  lowest sample, its period T the time between the two crossings (linearly interpolated).
- Spectra by Welch's method (scipy.signal.welch, Hann window, half-overlapping segments);
  Hm0 = 4 sqrt(m0), m0 = int S df; Tp = 1 / Fp with Young's (1995, Ocean Eng. 22, 669-686)
  weighted peak Fp = int f S^4 df / int S^4 df, steadier than the highest bin of a noisy
  estimate.
- Harmonics: the amplitudes of omega and 2 omega by least squares over the record.
- Mansard & Funke (1980, Proc. 17th ICCE, 154-172): at each frequency the Fourier
  coefficients B_p of three gauges at x_p are fitted, by least squares, with an incident
  and a reflected wave, B_p = Z_I exp(-i k x_p) + Z_R exp(+i k x_p), k from the linear
  dispersion relation (theory/linear.py); Kr = sqrt(sum |Z_R|^2 / sum |Z_I|^2) over a band.
  Their advice for the gauges' spacing: x_12 about L / 10, L / 6 < x_13 < L / 3, x_13 not
  L / 5 or 3 L / 10, where the fit is singular.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.integrate import trapezoid
from scipy.signal import welch

from sphwave.theory.linear import wavenumber


class ZeroCrossingWaves(NamedTuple):
    start: np.ndarray  # s, each wave's first down-crossing
    height: np.ndarray  # m
    period: np.ndarray  # s


def zero_crossing_waves(t: np.ndarray, eta: np.ndarray) -> ZeroCrossingWaves:
    """Waves between successive zero down-crossings of eta - mean(eta)."""
    t, eta = np.asarray(t, float), np.asarray(eta, float)
    e = eta - eta.mean()
    down = np.flatnonzero((e[:-1] > 0.0) & (e[1:] <= 0.0))
    # the crossing between samples i and i + 1, linearly interpolated
    tc = t[down] + (t[down + 1] - t[down]) * e[down] / (e[down] - e[down + 1])
    heights = np.array([eta[i + 1:j + 1].max() - eta[i + 1:j + 1].min()
                        for i, j in zip(down[:-1], down[1:], strict=True)])
    return ZeroCrossingWaves(tc[:-1], heights.reshape(-1), np.diff(tc))


def uniform(t: np.ndarray, eta: np.ndarray) -> tuple[np.ndarray, float]:
    """The record on a uniform grid of its median spacing (a resumed run's record may have
    a sample closer than the rest), and that spacing."""
    dt = float(np.median(np.diff(t)))
    grid = t[0] + dt * np.arange(int(np.floor((t[-1] - t[0]) / dt + 1e-9)) + 1)
    return np.interp(grid, t, eta), dt


def spectrum(t: np.ndarray, eta: np.ndarray, segments: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """(f, S(f)) by Welch's method over `segments` half-overlapping Hann segments (m^2 s)."""
    e, dt = uniform(np.asarray(t, float), np.asarray(eta, float))
    n = len(e)
    nper = max(8, int(2 * n / (segments + 1)))
    return welch(e, fs=1.0 / dt, window="hann", nperseg=min(nper, n), detrend="constant")


def hm0_tp(f: np.ndarray, s: np.ndarray) -> tuple[float, float]:
    """Hm0 = 4 sqrt(int S df) and the peak period Tp = 1 / Fp, Fp = int f S^4 / int S^4."""
    m0 = float(trapezoid(s, f))
    s4 = s**4
    return 4.0 * np.sqrt(m0), float(trapezoid(s4, f) / trapezoid(f * s4, f))


def harmonics(t: np.ndarray, eta: np.ndarray, omega: float, count: int = 2) -> np.ndarray:
    """Amplitudes of the first `count` harmonics n omega, fitted by least squares with a
    mean: eta ~ c + sum_n (a_n cos n omega t + b_n sin n omega t) -> sqrt(a_n^2 + b_n^2)."""
    t, eta = np.asarray(t, float), np.asarray(eta, float)
    cols = [np.ones_like(t)]
    for n in range(1, count + 1):
        cols += [np.cos(n * omega * t), np.sin(n * omega * t)]
    coef = np.linalg.lstsq(np.column_stack(cols), eta, rcond=None)[0]
    return np.hypot(coef[1::2], coef[2::2])


class Reflection(NamedTuple):
    f: np.ndarray  # Hz, the frequencies in the band
    incident: np.ndarray  # complex amplitudes Z_I (m) at the first gauge
    reflected: np.ndarray  # Z_R (m)
    kr: float  # sqrt(sum |Z_R|^2 / sum |Z_I|^2)


def mansard_funke(t: np.ndarray, etas: np.ndarray, x: np.ndarray, depth: float,
                  band: tuple[float, float], gravity: float = 9.81) -> Reflection:
    """Incident and reflected waves from three (or more) gauges at x (etas: gauges x
    samples, on the same times), by Mansard & Funke's least squares at each FFT frequency
    in `band` (Hz). Amplitudes are those of cos(omega t + phase) at the first gauge."""
    x = np.asarray(x, float) - float(x[0])
    records = [uniform(np.asarray(t, float), np.asarray(e, float)) for e in etas]
    dt = records[0][1]
    b = np.array([np.fft.rfft(r[0] - r[0].mean()) for r in records])  # gauges x freqs
    n = records[0][0].shape[0]
    f = np.fft.rfftfreq(n, dt)
    pick = np.flatnonzero((f >= band[0]) & (f <= band[1]) & (f > 0.0))
    if pick.size == 0:
        raise ValueError(f"no frequency of the record (df = {f[1]:.4g} Hz) lies in the band "
                         f"{band[0]:g}-{band[1]:g} Hz")
    zi, zr = np.empty(pick.size, complex), np.empty(pick.size, complex)
    for j, m in enumerate(pick):
        k = wavenumber(2.0 * np.pi * f[m], depth, gravity)
        zi[j], zr[j] = split(b[:, m] * 2.0 / n, x, k)
    kr = float(np.sqrt(np.sum(np.abs(zr) ** 2) / np.sum(np.abs(zi) ** 2)))
    return Reflection(f[pick], zi, zr, kr)


def split(b: np.ndarray, x: np.ndarray, k: float) -> tuple[complex, complex]:
    """Mansard & Funke's least squares at one frequency: (Z_I, Z_R) with
    b_p = Z_I exp(-i k x_p) + Z_R exp(+i k x_p), x measured from the first gauge."""
    a = np.column_stack([np.exp(-1j * k * x), np.exp(1j * k * x)])
    zi, zr = np.linalg.lstsq(a, b, rcond=None)[0]
    return complex(zi), complex(zr)


def complex_amplitude(t: np.ndarray, eta: np.ndarray, omega: float) -> complex:
    """B with eta ~ c + Re(B exp(i omega t)), by least squares (the convention of
    `split`: a wave a cos(omega t - k x + phi) has B = a exp(i (phi - k x)))."""
    t = np.asarray(t, float)
    m = np.column_stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t)])
    _, ca, sb = np.linalg.lstsq(m, np.asarray(eta, float), rcond=None)[0]
    return complex(ca, -sb)
