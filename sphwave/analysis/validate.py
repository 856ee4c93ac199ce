"""Compare a run's gauges with solitary-wave theory: `sphwave validate OUTDIR`."""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np

from sphwave.analysis.metrics import celerity, crest, shape_error, trailing_height
from sphwave.scene import SceneError, load_scene
from sphwave.theory.solitary import (
    first_order,
    first_order_celerity,
    first_order_k,
    grimshaw,
    grimshaw_celerity,
)


def gauge_metrics(outdir: str | Path) -> dict:
    """Crest height and time at each gauge (and the crest read by the water's volume, where
    the run recorded it), celerity between the first and last gauge, and shape errors
    against the first-order and Grimshaw waves (crest aligned, window |t - t_crest| <=
    2 / (k c), where the wave is above 7 % of H)."""
    outdir = Path(outdir)
    scene, x, t, eta = gauge_records(outdir)
    by_volume = _volume_records(outdir)
    depth = scene.domain.depth
    height = scene.wavemaker.height
    g = scene.fluid.gravity
    c1 = first_order_celerity(height, depth, g)
    window = 2.0 / (first_order_k(height, depth) * c1)
    not_reached = [float(x[j]) for j in range(len(x)) if not _passed(eta[:, j])]
    gauges = []
    for j, xj in enumerate(x):
        cr = crest(t, eta[:, j])
        gauges.append({
            "x": float(xj), "crest_time": cr.time, "crest_height": cr.height,
            "crest_height_over_H": cr.height / height, "H_over_h": cr.height / depth,
            "shape_error_first_order": shape_error(
                t, eta[:, j], lambda xi: first_order(xi, height, depth), c1, window),
            "shape_error_grimshaw": shape_error(
                t, eta[:, j], lambda xi: grimshaw(xi, height, depth),
                grimshaw_celerity(height, depth, g), window),
            "trailing_height": trailing_height(t, eta[:, j], 2.0 * window),
        })
        if by_volume is not None:  # the same crest read from the water's volume (probes.py)
            gauges[-1]["crest_height_volume"] = crest(t, by_volume[:, j]).height
            gauges[-1]["crest_height_volume_over_H"] = gauges[-1]["crest_height_volume"] / height
    times = np.array([gi["crest_time"] for gi in gauges])
    ok = np.array([float(v) not in not_reached for v in x]) & np.isfinite(times)
    c_meas = celerity(x[ok], times[ok]) if ok.sum() > 1 else float("nan")
    travel = float(times[-1] - times[0]) if len(x) > 1 else float("nan")
    metrics = {
        "scene": scene.name, "dp": scene.resolution.dp,
        "particles_per_depth": depth / scene.resolution.dp, "H": height, "h": depth,
        "gauges": gauges, "celerity": c_meas, "celerity_first_order": c1,
        "travel_time_first_to_last": travel,
        "celerity_first_to_last": float((x[-1] - x[0]) / travel) if travel else float("nan"),
        "celerity_grimshaw": grimshaw_celerity(height, depth, g),
        "celerity_error_first_order": c_meas / c1 - 1.0,
    }
    metrics["celerity_first_to_last_error"] = metrics["celerity_first_to_last"] / c1 - 1.0
    metrics["not_reached"] = not_reached
    return metrics


def _volume_records(outdir: Path) -> np.ndarray | None:
    """/gauges/eta_volume, or None for a run written before it was recorded."""
    with h5py.File(outdir / "timeseries.h5", "r") as f:
        return f["gauges/eta_volume"][:] if "gauges/eta_volume" in f else None


def gauge_records(outdir: Path):
    """The scene and the gauge records of a run folder, or a SceneError saying what is
    missing."""
    if not outdir.is_dir():
        raise SceneError(f"{outdir}: no such folder")
    for name in ("scene.resolved.toml", "timeseries.h5"):
        if not (outdir / name).is_file():
            raise SceneError(f"{outdir}: no {name} (not a sphwave run folder?)")
    scene = load_scene(outdir / "scene.resolved.toml")
    if scene.wavemaker is None:
        raise SceneError(f"{outdir}: the scene has no wavemaker: no wave to compare with "
                         "solitary-wave theory")
    try:
        with h5py.File(outdir / "timeseries.h5", "r") as f:
            if "gauges/eta" not in f:
                raise SceneError(f"{outdir}: timeseries.h5 has no gauges (the scene has no "
                                 "[gauges]; `sphwave gauges OUTDIR --x ...` reads them from "
                                 "the VTU files)")
            x, t, eta = f["gauges/x"][:], f["gauges/time"][:], f["gauges/eta"][:]
    except OSError as err:
        raise SceneError(f"{outdir}: timeseries.h5 is not readable ({err})") from err
    if len(t) < 3:
        raise SceneError(f"{outdir}: only {len(t)} gauge samples (the run stopped at the "
                         "start)")
    return scene, x, t, eta


def _passed(eta: np.ndarray) -> bool:
    """Whether the crest has passed a gauge: the record's highest sample lies inside it and
    the surface has fallen below half of it since."""
    finite = np.isfinite(eta)
    if finite.sum() < 3:
        return False
    i = int(np.nanargmax(eta))
    return 0 < i < len(eta) - 1 and eta[i] > 0.0 and bool(np.any(eta[i:] < 0.5 * eta[i]))


def seed_comparison(outdir: str | Path, metrics: dict) -> dict | None:
    """For the seed's plate scene at a lettered position: its Table 2 next to ours."""
    from sphwave.analysis.plate import read_seed_table

    scene = load_scene(Path(outdir) / "scene.resolved.toml")
    if scene.plate is None or not isinstance(scene.plate.position, str):
        return None
    seed = read_seed_table()[scene.plate.position]
    names = ("I", "II", "III")
    return {f"gauge_{n}": {"ours_H_over_h": g["H_over_h"],
                           "seed_H_over_h": seed[f"max_H_over_h_gauge_{n}"]}
            for n, g in zip(names, metrics["gauges"], strict=False)}


def write_validation(outdir: str | Path) -> dict:
    """validation.json and gauges_vs_theory.png in outdir; returns the metrics."""
    from sphwave.analysis.plots import plot_gauges_vs_theory

    metrics = gauge_metrics(outdir)
    if len(metrics["not_reached"]) == len(metrics["gauges"]):
        raise SceneError(f"{outdir}: the wave has not passed any gauge by the end of the run "
                         f"(gauges at x = {', '.join(f'{v:g}' for v in metrics['not_reached'])}"
                         " m; a crest, and the surface below half of it after): nothing to "
                         "compare with theory yet")
    seed = seed_comparison(outdir, metrics)
    if seed is not None:
        metrics["seed_table_2"] = seed
    (Path(outdir) / "validation.json").write_text(json.dumps(metrics, indent=2))
    plot_gauges_vs_theory(outdir, metrics, Path(outdir) / "gauges_vs_theory.png")
    return metrics


def summary(metrics: dict) -> str:
    """A few lines for the terminal."""
    lines = [f"{metrics['scene']}: dp = {metrics['dp']:g} m "
             f"({metrics['particles_per_depth']:g} particles per depth), H/h = "
             f"{metrics['H'] / metrics['h']:.3g}"]
    for g in metrics["gauges"]:
        lines.append(f"  x = {g['x']:5.2f} m: crest {g['crest_height_over_H']:.3f} H at t = "
                     f"{g['crest_time']:.3f} s; shape error {g['shape_error_first_order']:.3f} "
                     f"(sech^2), {g['shape_error_grimshaw']:.3f} (Grimshaw)")
    lines.append(f"  celerity {metrics['celerity_first_to_last']:.4f} m/s between the first and "
                 f"last gauge, theory {metrics['celerity_first_order']:.4f} m/s "
                 f"({100 * metrics['celerity_first_to_last_error']:+.2f} %)")
    if metrics.get("not_reached"):
        lines.append("  not yet passed by the wave (their figures are not crests): x = "
                     + ", ".join(f"{v:g}" for v in metrics["not_reached"]) + " m")
    return "\n".join(lines)
