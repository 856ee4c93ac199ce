"""Compare a run's gauges with solitary-wave theory: `sphwave validate OUTDIR`."""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np

from sphwave.analysis.metrics import celerity, crest, shape_error, trailing_height
from sphwave.analysis.solitary import (
    first_order,
    first_order_celerity,
    first_order_k,
    grimshaw,
    grimshaw_celerity,
)
from sphwave.scene import load_scene


def gauge_metrics(outdir: str | Path) -> dict:
    """Crest height and time at each gauge, celerity between the first and last gauge, and
    shape errors against the first-order and Grimshaw waves (crest aligned, window
    |t - t_crest| <= 2 / (k c), where the wave is above 7 % of H)."""
    outdir = Path(outdir)
    scene = load_scene(outdir / "scene.resolved.toml")
    depth = scene.domain.depth
    height = scene.wavemaker.height if scene.wavemaker else float("nan")
    g = scene.fluid.gravity
    with h5py.File(outdir / "timeseries.h5") as f:
        x = f["gauges/x"][:]
        t = f["gauges/time"][:]
        eta = f["gauges/eta"][:]
    c1 = first_order_celerity(height, depth, g)
    window = 2.0 / (first_order_k(height, depth) * c1)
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
    times = np.array([gi["crest_time"] for gi in gauges])
    c_meas = celerity(x, times) if len(x) > 1 else float("nan")
    return {
        "scene": scene.name, "dp": scene.resolution.dp,
        "particles_per_depth": depth / scene.resolution.dp, "H": height, "h": depth,
        "gauges": gauges, "celerity": c_meas, "celerity_first_order": c1,
        "celerity_grimshaw": grimshaw_celerity(height, depth, g),
        "celerity_error_first_order": c_meas / c1 - 1.0,
    }


def write_validation(outdir: str | Path) -> dict:
    metrics = gauge_metrics(outdir)
    (Path(outdir) / "validation.json").write_text(json.dumps(metrics, indent=2))
    return metrics
