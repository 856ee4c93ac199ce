"""The dam-break impact table: each run's wall sensors, raw and after running means.

    python viz/dam_break_impact.py OUTDIR [OUTDIR ...] [--windows 0 0.001 0.01 0.02]

Each OUTDIR is a run of cases/dam_break.toml (or a sweep's run folder); one Markdown row per
run and window: H/dp, the peak p / (rho0 g H) and its time T = t sqrt(g / H) per sensor.
"""

import argparse
import math
from pathlib import Path

import h5py

from sphwave.analysis.impact import running_mean
from sphwave.scene import load_scene

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("outdirs", type=Path, nargs="+")
parser.add_argument("--windows", type=float, nargs="+", default=[0.0, 0.001, 0.01, 0.02])
args = parser.parse_args()

first = True
for outdir in args.outdirs:
    scene = load_scene(outdir / "scene.resolved.toml")
    big, g = scene.domain.depth, scene.fluid.gravity
    with h5py.File(outdir / "timeseries.h5") as f:
        t, p, pts = f["probes/time"][:], f["probes/pressure"][:], f["probes/points"][:]
    if first:
        heads = " | ".join(f"z = {z / big:.1f} H: peak @ T" for _, z in pts)
        print(f"| run | H/dp | window | {heads} |")
        print("|---|---|---|" + "---|" * len(pts))
        first = False
    for w in args.windows:
        cells = []
        for j in range(len(pts)):
            star = p[:, j] / (scene.fluid.rho0 * g * big)
            m = running_mean(t, star, w) if w > 0 else star
            k = int(m.argmax())
            cells.append(f"{m[k]:.2f} @ {t[k] * math.sqrt(g / big):.2f}")
        label = "raw" if w == 0 else f"{w * 1000:g} ms"
        print(f"| {outdir.name} | {big / scene.resolution.dp:.0f} | {label} | "
              + " | ".join(cells) + " |")
