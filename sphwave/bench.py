"""Benchmark: particle-steps per second and peak memory of a standard 2D scene.

The standard scene is the seed's flume trimmed to 18 m with the Goring piston running and the
full physics of the seed (laminar viscosity, XSPH, MLS every 30 steps, symplectic, h = 1.3 dp).
Compilation is excluded (a warm-up step runs first); the timed part is `steps` full steps.
"""

from __future__ import annotations

import resource
import sys
import time
import tracemalloc

from sphwave.build import build_solver
from sphwave.scene import load_scene, scene_from_dict

STANDARD = {"name": "bench", "domain": {"length": 18.0}, "wavemaker": {"height": 0.024}}


def run_benchmark(dps: list[float], steps: int, case: str | None = None,
                  overrides: list[str] | tuple = ()) -> list[dict]:
    warm = build_solver(scene_from_dict({"domain": {"length": 1.0}, "resolution": {"dp": 0.04}}))
    warm.step()  # compile first, so that neither timing nor memory counts it
    results = []
    for dp in dps:
        ov = [*overrides, f"resolution.dp={dp}"]
        if case:
            scene = load_scene(case, ov)
        else:
            from sphwave.scene import apply_overrides

            scene = scene_from_dict(apply_overrides(STANDARD, ov))
        tracemalloc.start()
        solver = build_solver(scene)
        solver.step()
        t0 = time.perf_counter()
        for _ in range(steps):
            solver.step()
        wall = time.perf_counter() - t0
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
        n = solver.particles.n
        row = {"dp": dp, "particles": n, "steps": steps, "wall_s": wall,
               "particle_steps_per_s": n * steps / wall, "peak_array_MiB": peak / 2**20,
               "peak_rss_MiB": rss}
        results.append(row)
        print(f"dp = {dp:g} m: {n} particles, {steps} steps in {wall:.2f} s -> "
              f"{row['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s; peak memory: "
              f"arrays {row['peak_array_MiB']:.1f} MiB, process RSS {rss:.0f} MiB",
              file=sys.stdout, flush=True)
    return results
