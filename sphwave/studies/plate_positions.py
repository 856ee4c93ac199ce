"""`sphwave study plate-positions` runs the seed's plate at A-D and tabulates
the maxima next to the seed's Tables 2 and 5 (normalised as analysis/plate.py says). The
seed's Table 5 values are printed beside ours for reference; they cannot be compared one to
one without its normalisation.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from sphwave.analysis.plate import position_metrics, read_seed_table
from sphwave.io.folders import output_folder
from sphwave.io.tables import write_table
from sphwave.scene import Scene
from sphwave.studies.executors import run_all
from sphwave.studies.runs import RunSpec

POSITIONS = ("A", "B", "C", "D")


def position_specs(base: Scene, outroot: Path, positions=POSITIONS) -> list[RunSpec]:
    """`base` with the plate at each position, each run in outroot/<position>."""
    specs = []
    for pos in positions:
        scene = replace(base, name=f"{base.name}_{pos}", plate=replace(base.plate, position=pos))
        values = {"position": pos,
                  "particles_per_depth": scene.domain.depth / scene.resolution.dp}
        specs.append(RunSpec(scene, outroot / pos, values, position_metrics))
    return specs


def plate_positions(base: Scene, outroot: Path, positions=POSITIONS, progress: bool = True,
                    workers: int | None = None, scheduler: str | None = None,
                    threads: int | None = None) -> list[dict]:
    """Run `base` with the plate at each position (executors.run_all: in turn, or on Dask);
    write study.csv, study.md, study.json and the plots."""
    output_folder(outroot)
    rows = run_all(position_specs(base, outroot, positions), workers, scheduler, progress, threads)
    seed = read_seed_table()
    for row in rows:
        for key, value in seed.get(row["position"], {}).items():
            if key != "top_over_h":
                row[f"seed_{key}"] = value
    write_table(sorted(rows, key=lambda r: str(r["position"])), outroot, "study")
    from sphwave.analysis.plots import plot_plate_study

    plot_plate_study(outroot, [r["position"] for r in rows])
    return rows
