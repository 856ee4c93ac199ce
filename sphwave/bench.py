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
import tempfile
import time
import tracemalloc

import numba

from sphwave.build import build_solver
from sphwave.scene import apply_overrides, load_scene, scene_from_dict

STANDARD = {"name": "bench", "domain": {"length": 18.0}, "wavemaker": {"height": 0.024}}


def threading_report() -> str:
    """Numba's thread count and threading layer (the layer is known once a loop ran)."""
    try:
        layer = numba.threading_layer()
    except ValueError:
        layer = "not yet chosen"
    return f"{numba.get_num_threads()} Numba threads, threading layer {layer}"


def run_benchmark(dps: list[float], steps: int, case: str | None = None,
                  overrides: list[str] | tuple = (), profile: bool = False,
                  device: str = "cpu") -> list[dict]:
    coarse = _scene(case, [*overrides, "resolution.dp=0.05"])
    warm = build_solver(coarse, device)
    for _ in range(min(coarse.physics.filter_every, steps) + 2):  # compile first, so that
        warm.step()  # neither timing nor memory counts it
    print(f"sphwave bench: {threading_report()}", flush=True)
    if profile:
        return [profile_run(_scene(case, [*overrides, f"resolution.dp={dp}"]), steps, device)
                for dp in dps]
    results = []
    for dp in dps:
        scene = _scene(case, [*overrides, f"resolution.dp={dp}"])
        tracemalloc.start()
        solver = build_solver(scene, device)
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
               "peak_rss_MiB": rss, "bytes_per_particle": peak / n, "sorts": solver.sorts}
        results.append(row)
        print(f"dp = {dp:g} m: {n} particles, {steps} steps in {wall:.2f} s -> "
              f"{row['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s "
              f"({1e9 * wall / (n * steps):.0f} ns per particle-step, {solver.sorts} sorts); "
              f"peak memory: arrays {row['peak_array_MiB']:.1f} MiB "
              f"({row['bytes_per_particle']:.0f} B per particle), process RSS {rss:.0f} MiB",
              file=sys.stdout, flush=True)
    return results


def profile_run(scene, steps: int, device: str = "cpu") -> dict:
    """`steps` steps of the scene as `sphwave run` makes them; prints the phase table."""
    from sphwave.profiling import phase_table, profile_phases
    from sphwave.run import make_simulation

    with tempfile.TemporaryDirectory() as out:
        sim = make_simulation(scene, out, max_steps=steps, progress=False, device=device)
        times = profile_phases(sim)
        sim.run()
    n = sim.solver.particles.n
    print(f"dp = {scene.resolution.dp:g} m: {n} particles, {sim.steps} steps to t = "
          f"{sim.t:.4g} s in {sim.wall_time:.2f} s "
          f"({sim.particle_steps_per_second / 1e6:.2f} M particle-steps/s, "
          f"{sim.solver.sorts} sorts)\n{phase_table(times, sim.wall_time)}", flush=True)
    return {"dp": scene.resolution.dp, "particles": n, "steps": sim.steps,
            "wall_s": sim.wall_time, "phases": dict(times.total)}


def _scene(case: str | None, overrides: list[str]):
    if case:
        return load_scene(case, overrides)
    return scene_from_dict(apply_overrides(STANDARD, overrides))
