"""`sphwave bench` measures what it says: the scene's particles, the steps it timed, a rate
no slower than a stopwatch around the whole call, memory that holds the solver's arrays;
and it refuses a bad override by name."""

import time

import numpy as np
import pytest

from sphwave.bench import STANDARD, run_benchmark
from sphwave.build import build_geometry, build_solver
from sphwave.scene import SceneError, apply_overrides, scene_from_dict


def test_bench_reports_throughput_and_memory(capsys):
    overrides = ["physics.xsph=0", "resolution.dp=0.05"]
    start = time.perf_counter()
    (row,) = run_benchmark([0.05], steps=3, overrides=["physics.xsph=0"])
    stopwatch = time.perf_counter() - start
    scene = scene_from_dict(apply_overrides(STANDARD, overrides))
    assert row["particles"] == build_geometry(scene)[0].n and row["steps"] == 3
    # the bench times only its steps: its rate is at least that of the whole call (which
    # also compiles, builds and warms up)
    assert row["wall_s"] < stopwatch
    assert row["particle_steps_per_s"] >= row["particles"] * 3 / stopwatch
    # the traced peak holds at least the solver's own arrays, and the process holds that
    solver = build_solver(scene)
    arrays = sum(a.nbytes for a in (*vars(solver.particles).values(), *vars(solver).values())
                 if isinstance(a, np.ndarray))
    assert row["peak_array_MiB"] >= arrays / 2**20
    assert row["peak_rss_MiB"] >= row["peak_array_MiB"]
    out = capsys.readouterr().out
    assert f"{row['particles']} particles, 3 steps" in out
    assert f"{row['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s" in out


def test_bench_refuses_an_unknown_key():
    with pytest.raises(SceneError, match="physics.xspj"):
        run_benchmark([0.05], steps=1, overrides=["physics.xspj=0"])
