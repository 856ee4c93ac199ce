"""`sphwave study plate-positions` runs the seed's plate at A-D and tabulates
the maxima next to the seed's Tables 2 and 5 (normalised as analysis/plate.py says). The
seed's Table 5 values are printed beside ours for reference; they cannot be compared one to
one without its normalisation.
"""

from __future__ import annotations

import sys
import time
from dataclasses import replace
from pathlib import Path

from sphwave.analysis.plate import position_metrics, read_seed_table
from sphwave.callbacks import InstabilityError
from sphwave.io.tables import write_table
from sphwave.run import make_simulation
from sphwave.scene import Scene

POSITIONS = ("A", "B", "C", "D")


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
        row = {"position": pos, "particles_per_depth": scene.domain.depth / scene.resolution.dp,
               "particles": sim.solver.particles.n}
        try:
            sim.run()
            row["status"] = "ok"
        except InstabilityError as err:  # keep going; the table says where it stopped
            row["status"] = f"stopped at t = {sim.t:.3g} s"
            print(f"sphwave: position {pos}: {err}", file=sys.stderr)
        row["wall_s"] = time.perf_counter() - start
        row.update(position_metrics(outdir, scene))
        for key, value in seed.get(pos, {}).items():
            if key != "top_over_h":
                row[f"seed_{key}"] = value
        rows.append(row)
        write_table(sorted(rows, key=lambda r: str(r["position"])), outroot, "study")
    from sphwave.analysis.plots import plot_plate_study

    plot_plate_study(outroot, [r["position"] for r in rows])
    return rows
