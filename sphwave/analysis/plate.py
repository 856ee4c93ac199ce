"""The plate's records against the seed: its Tables 2 and 5, and the peaks of a plate run.

Normalisation (the seed does not define its own): pressure and force are the *wave* parts,
the record minus its still-water value at t = 0, made non-dimensional as
    p* = max(p - p0) / (rho0 g H),     F* = max |F_z - F_z0| / (rho0 g H L)
(maxima of a 0.1-s running mean; see `position_metrics`)
with H the target wave height and L the plate length.
"""

from __future__ import annotations

import csv
from pathlib import Path

import h5py
import numpy as np

from sphwave.analysis.metrics import crest
from sphwave.scene import Scene

SEED_TABLE = Path(__file__).parent.parent / "data" / "seed_tables.csv"  # copy of shared/data


def read_seed_table(path: Path | None = None) -> dict[str, dict[str, float]]:
    """The seed's Tables 2 and 5 by position."""
    path = Path(path) if path else SEED_TABLE
    rows = [line for line in path.read_text().splitlines() if line and not line.startswith("#")]
    return {r["position"]: {k: float(v) for k, v in r.items() if k != "position"}
            for r in csv.DictReader(rows)}


def running_mean(values: np.ndarray, n: int) -> np.ndarray:
    """Centred running mean over n samples (shorter at the ends)."""
    n = max(1, int(n))
    k = np.ones(n)
    return np.convolve(values, k, mode="same") / np.convolve(np.ones_like(values), k, "same")


def position_metrics(outdir: Path, scene: Scene, window: float = 0.1) -> dict[str, float]:
    """Max H/h at each gauge, and the peak wave pressure above the plate at gauge II and
    peak |wave force| (SI and non-dimensional). WCSPH pressures carry particle-scale acoustic
    noise, so the peaks are taken of a centred `window`-second running mean (the wave's own
    time scale 2/(kc) is 0.9 s); the raw peaks are kept beside them."""
    depth, height = scene.domain.depth, scene.wavemaker.height
    rho_g = scene.fluid.rho0 * scene.fluid.gravity
    with h5py.File(outdir / "timeseries.h5") as f:
        t, eta = f["gauges/time"][:], f["gauges/eta"][:]
        tp = f["plate/time"][:]
        p_wave = f["plate/pressure_above"][:] - f["plate/pressure_above"][0]
        f_wave = f["plate/force_z"][:] - f["plate/force_z"][0]
    out = {f"max_H_over_h_gauge_{name}": crest(t, eta[:, j]).height / depth
           for j, name in enumerate(("I", "II", "III")[: eta.shape[1]])}
    n = round(window / np.median(np.diff(tp))) if len(tp) > 1 else 1
    p_peak = float(np.max(running_mean(p_wave, n)))
    f_peak = float(np.max(np.abs(running_mean(f_wave, n))))
    out.update({"max_wave_pressure_Pa": p_peak, "max_wave_force_N_per_m": f_peak,
                "raw_max_wave_pressure_Pa": float(np.max(p_wave)),
                "raw_max_abs_wave_force_N_per_m": float(np.max(np.abs(f_wave))),
                "max_nondim_pressure": p_peak / (rho_g * height),
                "max_nondim_force": f_peak / (rho_g * height * scene.plate.length)})
    return out
