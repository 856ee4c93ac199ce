"""Wave spectra and their linear components.

JONSWAP (Hasselmann et al. 1973), in frequency f (Hz) with peak fp = 1 / Tp:

    S(f) = alpha g^2 (2 pi)^-4 f^-5 exp(-5/4 (fp / f)^4) gamma^r,
    r = exp(-(f - fp)^2 / (2 sigma^2 fp^2)),  sigma = 0.07 (f <= fp), 0.09 (f > fp);

gamma = 1 is Pierson & Moskowitz (1964). alpha is set so that the spectrum's variance
int_0^inf S df is Hm0^2 / 16. A sea is the sum of N components at f_i = n_i df, whole
multiples of df = (BAND[1] - BAND[0]) fp / N from about BAND[0] fp on, with amplitudes
a_i = sqrt(2 S(f_i) df) (the variance of each is a_i^2 / 2) and random phases: so the sea
repeats after 1 / df, and over any window of that length its variance is exactly
sum a_i^2 / 2, with no sampling scatter (the deterministic-amplitude design). A focused
(NewWave) group (Tromans et al. 1991) takes
a_i = A S(f_i) df / sum_j S(f_j) df, so that its crest is A where the phases meet.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import quad

BAND = (0.5, 3.0)  # the components' frequencies, in units of fp


def _shape(f: np.ndarray, fp: float, gamma: float) -> np.ndarray:
    """JONSWAP without alpha g^2 (2 pi)^-4 (0 at f = 0)."""
    f = np.asarray(f, dtype=np.float64)
    out = np.zeros_like(f)
    pos = f > 0.0
    fq = f[pos]
    sigma = np.where(fq <= fp, 0.07, 0.09)
    r = np.exp(-((fq - fp) ** 2) / (2.0 * sigma**2 * fp**2))
    out[pos] = fq**-5 * np.exp(-1.25 * (fp / fq) ** 4) * gamma**r
    return out


def jonswap(f: np.ndarray, hm0: float, tp: float, gamma: float = 3.3) -> np.ndarray:
    """S(f) (m^2 s) whose variance is Hm0^2 / 16."""
    fp = 1.0 / tp
    one = lambda x: float(_shape(np.array([x]), fp, gamma)[0])  # noqa: E731
    # the integral in two pieces around the peak, where gamma^r is sharp
    total = quad(one, 0.0, fp, limit=200)[0] + quad(one, fp, np.inf, limit=200)[0]
    return hm0**2 / 16.0 * _shape(f, fp, gamma) / total


def components(tp: float, count: int) -> tuple[np.ndarray, float]:
    """The components' frequencies f_i = n_i df (Hz), from the multiple of df nearest
    BAND[0] fp (at least df), and df."""
    lo, hi = BAND[0] / tp, BAND[1] / tp
    df = (hi - lo) / count
    first = max(1, round(lo / df))
    return df * (first + np.arange(count)), df


def random_sea(hm0: float, tp: float, gamma: float, count: int, seed: int
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(f_i, a_i, phase_i) of a random-phase sea: a_i = sqrt(2 S df), phases uniform in
    [0, 2 pi) from numpy's PCG64 generator seeded with `seed` (the same seed, the same sea)."""
    f, df = components(tp, count)
    amp = np.sqrt(2.0 * jonswap(f, hm0, tp, gamma) * df)
    phase = np.random.default_rng(seed).uniform(0.0, 2.0 * np.pi, count)
    return f, amp, phase


def newwave(crest: float, tp: float, gamma: float, count: int
            ) -> tuple[np.ndarray, np.ndarray]:
    """(f_i, a_i) of a NewWave group whose linear crest is `crest` (m): a_i proportional
    to S(f_i), summing to the crest."""
    f, _ = components(tp, count)
    s = jonswap(f, 1.0, tp, gamma)
    return f, crest * s / s.sum()
