"""What accuracy costs in time: `sphwave study accuracy CASE.toml --ppd 10 20 40`.

Runs the case at each resolution (particles per depth, ppd = depth / dp) and tabulates error
metrics beside wall time and particle count, with the observed order of convergence between
rungs, p = log(e_coarse / e_fine) / log(ppd_fine / ppd_coarse). The reference is stated in
the table: solitary-wave theory for a flume (crest height H, celerity sqrt(g (h + H)), the
sech^2 shape), and the finest rung (self-convergence) for the plate's peak force.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from pathlib import Path

import h5py
import numpy as np

from sphwave.analysis.validate import gauge_metrics
from sphwave.io.tables import write_table
from sphwave.run import make_simulation
from sphwave.scene import Scene


def _rung(scene: Scene, ppd: float, outdir: Path, progress: bool) -> dict:
    dp = scene.domain.depth / ppd
    scene = replace(scene, name=f"{scene.name}_ppd{ppd:g}",
                    resolution=replace(scene.resolution, dp=dp))
    sim = make_simulation(scene, outdir, progress=progress)
    start = time.perf_counter()
    sim.run()
    wall = time.perf_counter() - start
    m = gauge_metrics(outdir)
    row = {"ppd": ppd, "dp": dp, "particles": sim.solver.particles.n, "steps": sim.steps,
           "wall_s": wall, "celerity_error": abs(m["celerity_first_to_last_error"])}
    for g in m["gauges"]:
        row[f"crest_error_x{g['x']:g}"] = abs(g["crest_height_over_H"] - 1.0)
        row[f"shape_error_x{g['x']:g}"] = g["shape_error_first_order"]
    if scene.plate is not None:
        with h5py.File(outdir / "timeseries.h5") as f:
            force = f["plate/force_z"][:]
        row["peak_force_N_per_m"] = float(np.max(force - force[0]))
    return row


def accuracy_ladder(scene: Scene, ppds: list[float], outroot: Path,
                    progress: bool = True) -> list[dict]:
    outroot.mkdir(parents=True, exist_ok=True)
    rows = []
    for ppd in sorted(ppds):
        rows.append(_rung(scene, ppd, outroot / f"ppd{ppd:g}", progress))
        _finish(rows, outroot)
    return rows


def _finish(rows: list[dict], outroot: Path) -> None:
    if "peak_force_N_per_m" in rows[0]:  # self-convergence against the finest rung
        ref = rows[-1]["peak_force_N_per_m"]
        for r in rows:
            r["peak_force_error_vs_finest"] = abs(r["peak_force_N_per_m"] / ref - 1.0)
    errors = [k for k in rows[0] if k.endswith("_error") or "_error_" in k]
    for coarse, fine in zip(rows, rows[1:], strict=False):
        for k in errors:
            ec, ef = coarse.get(k), fine.get(k)
            ok = ec and ef and ec > 0 and ef > 0
            fine[f"order_{k}"] = (math.log(ec / ef) / math.log(fine["ppd"] / coarse["ppd"])
                                  if ok else float("nan"))
    shown = [c for k in errors for c in (k, f"order_{k}")]
    write_table(rows, outroot, "accuracy", ["ppd", "particles", "steps", "wall_s", *shown],
                "Errors are relative; order_X is the observed order of X from the rung above. "
                "Reference: theory (crest H, celerity sqrt(g(h+H)), sech^2 shape) for the "
                "gauges; the finest rung for the plate's peak force.")
    _plot(rows, errors, outroot / "accuracy.png")


def _plot(rows: list[dict], errors: list[str], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for ax, key, label in ((axes[0], "wall_s", "wall time (s, 2 cores)"),
                           (axes[1], "particles", "particles")):
        xs = [r[key] for r in rows]
        for k in errors:
            err = [r.get(k, float("nan")) for r in rows]
            if any(e and e > 0 for e in err):
                ax.loglog(xs, err, "o-", label=k)
        for r in rows:
            ax.annotate(f"{r['ppd']:g} ppd", (r[key], min(e for e in _all(rows, errors))),
                        fontsize=7, rotation=90)
        ax.set(xlabel=label)
    axes[0].set(ylabel="relative error", title="what accuracy costs in time")
    axes[1].set(title="and in particles")
    axes[1].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _all(rows: list[dict], errors: list[str]) -> list[float]:
    """Every positive error in the table (for placing the labels)."""
    return [r[k] for r in rows for k in errors if r.get(k) and r[k] > 0] or [1e-4]
