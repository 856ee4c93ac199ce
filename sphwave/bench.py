"""Benchmark: particle-steps per second and peak memory of a standard 2D scene.

The standard scene is the seed's flume trimmed to 18 m with the Goring piston running and the
default physics: the seed's effects (laminar viscosity, XSPH, MLS every 30 steps, symplectic)
with Wendland C2 at h = 2 dp and the ghost-node walls; override any key to compare.
Compilation is excluded: a coarse copy of the same scene first runs past the first density
filter and wall reset, which compile (or load from the cache) only when they first fire. The
timed part is `steps` full steps.
"""

from __future__ import annotations

import resource
import sys
import time
import tracemalloc

from sphwave.build import build_solver
from sphwave.scene import apply_overrides, load_scene, scene_from_dict

STANDARD = {"name": "bench", "domain": {"length": 18.0}, "wavemaker": {"height": 0.024}}


def run_benchmark(dps: list[float], steps: int, case: str | None = None,
                  overrides: list[str] | tuple = ()) -> list[dict]:
    coarse = _scene(case, [*overrides, "resolution.dp=0.05"])
    warm = build_solver(coarse)
    for _ in range(min(coarse.physics.filter_every, steps) + 2):  # compile first, so that
        warm.step()  # neither timing nor memory counts it
    results = []
    for dp in dps:
        scene = _scene(case, [*overrides, f"resolution.dp={dp}"])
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


def _scene(case: str | None, overrides: list[str]):
    if case:
        return load_scene(case, overrides)
    return scene_from_dict(apply_overrides(STANDARD, overrides))
