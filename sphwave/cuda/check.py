"""The GPU check, for a machine with an NVIDIA GPU: `python -m sphwave.cuda.check`.

In under ten minutes it prints, as a Markdown table for docs/validation.md:
1. `bench` on the GPU at about 0.2, 1 and 4 million particles (the standard flume, spacings
   that divide its depth), in float64 and float32 (`resolution.precision`, --precision):
   particle-steps/s, and the ratio to a CPU figure (--cpu-rate, by default the 2-core AMD
   EPYC's 2.4 M particle-steps/s at dp = 0.02 m, 2026-12-17/18);
2. the main job (cases/solitary_plate.toml) and, when given (--dualsphysics), the
   DualSPHysics scene, on the GPU, to a shortened end (--end), with their wall times;
3. the crests of a short flume run on the GPU, in each precision, against the same run in
   float64 on this machine's CPU: the largest eta at each gauge and when, the difference in
   units of H (goal: 0.2 %).
Each item is run on its own; one that fails prints its error and the next goes on.
"""

from __future__ import annotations

import argparse
import tempfile
import time
import traceback
from pathlib import Path

import h5py
import numpy as np

# spacings dividing the standard flume's depth (0.2 m): 45, 103 and 206 per depth, for
# 0.20, 1.01 and 3.9 million particles
BENCH_DP = {"0.2 M": 0.2 / 45, "1 M": 0.2 / 103, "4 M": 0.2 / 206}
CREST_CASE = ["cases/solitary_flume_short.toml", "resolution.dp=0.02", "time.end=3.0",
              "output.vtu=false"]


def bench_rows(cpu_rate: float, steps: int, precision: str) -> list[str]:
    from sphwave.bench import run_benchmark

    rows = []
    for label, dp in BENCH_DP.items():
        r = run_benchmark([dp], steps, overrides=[f"resolution.precision={precision}"],
                          device="cuda")[0]
        rate = r["particle_steps_per_s"]
        rows.append(f"| bench, {label}, {precision} | {r['particles']:,} | {r['wall_s']:.2f} s for "
                    f"{steps} steps | {rate / 1e6:.1f} M | {rate / cpu_rate:.0f}x |")
    return rows


def timed_run(case: str, overrides: list[str], device: str, out: Path) -> tuple[float, int]:
    from sphwave.run import make_simulation
    from sphwave.scene import load_scene

    sim = make_simulation(load_scene(case, overrides), out, progress=False, device=device)
    t0 = time.perf_counter()
    sim.run()
    return time.perf_counter() - t0, sim.solver.particles.n


def crests(out: Path) -> tuple[np.ndarray, np.ndarray]:
    with h5py.File(out / "timeseries.h5") as f:
        t, eta = f["gauges/time"][()], f["gauges/eta"][()]
    k = eta.argmax(axis=0)
    return eta.max(axis=0), t[k]


def crest_rows(tmp: Path, precisions: list[str]) -> list[str]:
    """The crest comparison (item 3), one row per GPU precision."""
    from sphwave.scene import load_scene

    rows = []
    try:
        cpu_out = tmp / "crest_cpu"
        cpu_wall = timed_run(CREST_CASE[0], CREST_CASE[1:], "cpu", cpu_out)[0]
        cpu_eta, cpu_t = crests(cpu_out)
    except Exception:
        traceback.print_exc()
        return rows
    height = load_scene(CREST_CASE[0], CREST_CASE[1:]).wavemaker.height
    for precision in precisions:
        try:
            out = tmp / f"crest_cuda_{precision}"
            case = [*CREST_CASE[1:], f"resolution.precision={precision}"]
            wall = timed_run(CREST_CASE[0], case, "cuda", out)[0]
            eta, t = crests(out)
            d_eta = np.abs(eta - cpu_eta).max() / height
            d_t = np.abs(t - cpu_t).max()
            rows.append(f"| crests, flume to 3 s: GPU {precision} {wall:.1f} s, CPU float64 "
                        f"{cpu_wall:.1f} s | | largest crest difference {100 * d_eta:.3f} % "
                        f"of H, {1e3 * d_t:.1f} ms | | |")
        except Exception:
            traceback.print_exc()
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cpu-rate", type=float, default=2.4e6,
                    help="CPU particle-steps/s to compare with (default 2.4e6)")
    ap.add_argument("--steps", type=int, default=100, help="bench steps (default 100)")
    ap.add_argument("--end", type=float, default=2.0, help="end of the scene runs (s)")
    ap.add_argument("--dualsphysics", help="the DualSPHysics scene (TOML) to time too")
    ap.add_argument("--precision", nargs="+", choices=["float64", "float32"],
                    default=["float64", "float32"], help="pair-loop precisions to bench and "
                    "to compare crests in (default: both)")
    args = ap.parse_args(argv)
    from sphwave.cuda.solver import gpu_available

    if not gpu_available():
        print("sphwave.cuda.check: no CUDA GPU found; nothing to check")
        return 2
    lines = ["| item | particles | wall time | particle-steps/s | vs CPU |",
             "|---|---:|---:|---:|---:|"]
    for precision in args.precision:
        try:
            lines += bench_rows(args.cpu_rate, args.steps, precision)
        except Exception:
            traceback.print_exc()
    scenes = [("main job", "cases/solitary_plate.toml")]
    if args.dualsphysics:
        scenes.append(("DualSPHysics scene", args.dualsphysics))
    with tempfile.TemporaryDirectory() as tmp:
        for label, case in scenes:
            try:
                wall, n = timed_run(case, [f"time.end={args.end}", "output.vtu=false"], "cuda",
                                    Path(tmp) / label.replace(" ", "_"))
                lines.append(f"| {label}, to {args.end} s | {n:,} | {wall:.1f} s | | |")
            except Exception:
                traceback.print_exc()
        lines += crest_rows(Path(tmp), args.precision)
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
