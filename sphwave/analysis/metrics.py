"""Metrics of gauge records: crest height and time, celerity, shape error, trailing waves."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Crest:
    time: float  # s
    height: float  # m


def crest(time: np.ndarray, eta: np.ndarray) -> Crest:
    """The highest sample of a gauge record, refined by a parabola through its neighbours."""
    i = int(np.nanargmax(eta))
    if 0 < i < len(eta) - 1:
        y0, y1, y2 = eta[i - 1], eta[i], eta[i + 1]
        denom = y0 - 2.0 * y1 + y2
        if denom < 0.0:
            off = 0.5 * (y0 - y2) / denom
            dt = time[i + 1] - time[i]
            return Crest(float(time[i] + off * dt), float(y1 - 0.25 * (y0 - y2) * off))
    return Crest(float(time[i]), float(eta[i]))


def celerity(x: np.ndarray, crest_times: np.ndarray) -> float:
    """Crest speed from a least-squares line x = c t + x0 through the gauges' crest times;
    NaN when fewer than two distinct finite times."""
    t, x = np.asarray(crest_times, dtype=float), np.asarray(x, dtype=float)
    ok = np.isfinite(t)
    if ok.sum() < 2 or np.ptp(t[ok]) == 0.0:
        return float("nan")
    slope, _ = np.polyfit(t[ok], x[ok], 1)
    return float(slope)


def shape_error(time: np.ndarray, eta: np.ndarray, theory, c: float, window: float) -> float:
    """RMS difference between a record and a theory profile eta(xi) (crest aligned with the
    record's crest), over |t - t_crest| <= window, normalised by the record's crest height."""
    cr = crest(time, eta)
    sel = np.abs(time - cr.time) <= window
    model = theory(-c * (time[sel] - cr.time))
    return float(np.sqrt(np.mean((eta[sel] - model) ** 2)) / cr.height)


def trailing_height(time: np.ndarray, eta: np.ndarray, after: float) -> float:
    """Largest |eta| later than `after` seconds past the crest (dispersive tail, m)."""
    cr = crest(time, eta)
    sel = time > cr.time + after
    return float(np.abs(eta[sel]).max()) if sel.any() else float("nan")
