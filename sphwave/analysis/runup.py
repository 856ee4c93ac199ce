"""Run-up from a run's timeseries.h5: the highest water on each face (/runup, runup.py) and
the incident wave's crest at the gauges before the face, next to the laws for a vertical wall
(Su & Mirie 1980) and a plane beach (Synolakis 1987) in theory/solitary.py."""

from __future__ import annotations

import math
from pathlib import Path

import h5py
import numpy as np


def face_maxima(outdir: str | Path, reading: str = "runup"
                ) -> dict[str, tuple[float, float, float]]:
    """{face name: (largest run-up over the still level (m), its time (s), where (x, m))}
    from /runup, by the water's top (`reading` "runup") or its contact with the face
    ("contact"; runup.py); a face no water ever touched is left out, and every face where
    the file has no such reading (no /runup, or no contact reading: written before it was)."""
    where = {"runup": "x", "contact": "contact_x"}[reading]
    with h5py.File(Path(outdir) / "timeseries.h5") as f:
        if f"runup/{reading}" not in f:
            return {}
        names = [n.decode() for n in f["runup/faces"][:]]
        t, runup, x = f["runup/time"][:], f[f"runup/{reading}"][:], f[f"runup/{where}"][:]
    out = {}
    for i, name in enumerate(names):
        column = runup[:, i]
        if np.isfinite(column).any():
            k = int(np.nanargmax(column))
            out[name] = (float(column[k]), float(t[k]), float(x[k, i]))
    return out


def incident_crest(outdir: str | Path, before: float) -> tuple[float, float]:
    """The mean over the gauges at x < `before` (m) of the largest eta by the kernel sum
    and by volume (m), over the run (the incident wave's crest, while the reflection has not
    come back past them)."""
    with h5py.File(Path(outdir) / "timeseries.h5") as f:
        x = f["gauges/x"][:]
        eta, vol = f["gauges/eta"][:], f["gauges/eta_volume"][:]
    sel = x < before
    if not sel.any():
        return math.nan, math.nan
    return float(np.nanmax(eta[:, sel], axis=0).mean()), float(np.nanmax(vol[:, sel],
                                                                          axis=0).mean())


def gauge_maximum(outdir: str | Path, x: float) -> float:
    """The largest eta by the kernel sum at the gauge nearest x (m)."""
    with h5py.File(Path(outdir) / "timeseries.h5") as f:
        xs, eta = f["gauges/x"][:], f["gauges/eta"][:]
    return float(np.nanmax(eta[:, int(np.argmin(abs(xs - x)))]))
