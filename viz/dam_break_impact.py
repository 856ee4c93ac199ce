"""The dam-break impact table: each run's wall sensors, raw and after trailing means.

    python viz/dam_break_impact.py OUTDIR [OUTDIR ...] [--windows 0 0.001 0.01 0.02]

Each OUTDIR is a run of cases/dam_break.toml (or a sweep's run folder); one Markdown row per
run and window: H/dp, the peak p / (rho0 g H) and its time T = t sqrt(g / H) per sensor
(analysis/impact.py's sensor_metrics).
"""

import argparse
from pathlib import Path

import h5py

from sphwave.analysis.impact import sensor_metrics
from sphwave.scene import load_scene

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("outdirs", type=Path, nargs="+")
parser.add_argument("--windows", type=float, nargs="+", default=[0.0, 0.001, 0.01, 0.02])
args = parser.parse_args()

first = True
for outdir in args.outdirs:
    scene = load_scene(outdir / "scene.resolved.toml")
    big = scene.domain.depth
    with h5py.File(outdir / "timeseries.h5") as f:
        pts = f["probes/points"][:]
    tags = [f"z{z:g}" if z > 0.0 else f"x{x:g}" for x, z in pts]
    if first:
        heads = " | ".join(f"{tag}: peak @ T" for tag in tags)
        print(f"| run | H/dp | window | {heads} |")
        print("|---|---|---|" + "---|" * len(tags))
        first = False
    for w in args.windows:
        m = sensor_metrics(outdir, scene, w)  # (window 0: the record itself)
        cells = [f"{m[f'peak_mean_{tag}']:.2f} @ {m[f'peak_mean_T_{tag}']:.2f}" for tag in tags]
        label = "raw" if w == 0 else f"{w * 1000:g} ms"
        print(f"| {outdir.name} | {big / scene.resolution.dp:.0f} | {label} | "
              + " | ".join(cells) + " |")
