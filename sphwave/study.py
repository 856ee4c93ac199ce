"""Parametric studies: `sphwave study plate-positions` runs the seed's plate at A-D and tabulates
the maxima next to the seed's Tables 2 and 5.

Normalisation (the seed does not define its own): pressure and force are the *wave* parts,
the record minus its still-water value at t = 0, made non-dimensional as
    p* = max(p - p0) / (rho0 g H),     F* = max(F_z - F_z0) / (rho0 g H L)
with H the target wave height and L the plate length. The seed's Table 5 values are printed
beside ours for reference; they cannot be compared one to one without its normalisation.
"""

from __future__ import annotations

import csv
import time
from dataclasses import replace
from pathlib import Path

import h5py
import numpy as np

from sphwave.analysis.metrics import crest
from sphwave.io.tables import write_table
from sphwave.run import make_simulation
from sphwave.scene import Scene

POSITIONS = ("A", "B", "C", "D")
SEED_TABLE = Path(__file__).parent / "data" / "seed_tables.csv"  # copy of shared/data


def read_seed_table(path: Path | None = None) -> dict[str, dict[str, float]]:
    """The seed's Tables 2 and 5 by position."""
    path = Path(path) if path else SEED_TABLE
    rows = [line for line in path.read_text().splitlines() if line and not line.startswith("#")]
    return {r["position"]: {k: float(v) for k, v in r.items() if k != "position"}
            for r in csv.DictReader(rows)}


def position_metrics(outdir: Path, scene: Scene) -> dict[str, float]:
    """Max H/h at each gauge, and max wave pressure and force (SI and non-dimensional)."""
    depth, height = scene.domain.depth, scene.wavemaker.height
    rho_g = scene.fluid.rho0 * scene.fluid.gravity
    with h5py.File(outdir / "timeseries.h5") as f:
        t, eta = f["gauges/time"][:], f["gauges/eta"][:]
        p_above = f["plate/pressure_above"][:]
        force = f["plate/force_z"][:]
    out = {f"max_H_over_h_gauge_{name}": crest(t, eta[:, j]).height / depth
           for j, name in enumerate(("I", "II", "III")[: eta.shape[1]])}
    dp_wave = float(np.max(p_above - p_above[0]))
    df_wave = float(np.max(force - force[0]))
    out.update({"max_wave_pressure_Pa": dp_wave, "max_wave_force_N_per_m": df_wave,
                "max_nondim_pressure": dp_wave / (rho_g * height),
                "max_nondim_force": df_wave / (rho_g * height * scene.plate.length)})
    return out


def plate_positions(base: Scene, outroot: Path, positions=POSITIONS, progress: bool = True
                    ) -> list[dict]:
    """Run `base` with the plate at each position; write study.csv, study.md, study.json."""
    outroot.mkdir(parents=True, exist_ok=True)
    seed = read_seed_table()
    rows = []
    for pos in positions:
        scene = replace(base, name=f"{base.name}_{pos}", plate=replace(base.plate, position=pos))
        outdir = outroot / pos
        sim = make_simulation(scene, outdir, progress=progress)
        start = time.perf_counter()
        sim.run()
        row = {"position": pos, "particles_per_depth": scene.domain.depth / scene.resolution.dp,
               "particles": sim.solver.particles.n, "wall_s": time.perf_counter() - start,
               **position_metrics(outdir, scene)}
        for key, value in seed.get(pos, {}).items():
            if key != "top_over_h":
                row[f"seed_{key}"] = value
        rows.append(row)
        write_table(rows, outroot, "study")
    from sphwave.analysis.plots import plot_plate_study

    plot_plate_study(outroot, [r["position"] for r in rows])
    return rows
