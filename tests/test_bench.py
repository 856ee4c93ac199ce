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


def test_bench_profile_accounts_for_the_run_phase_by_phase(capsys):
    """`--profile`: a full run's steps (callbacks and writers included); the phases are
    exclusive, so with the rest between them they add up to the time loop's wall time."""
    (row,) = run_benchmark([0.05], steps=30, overrides=["physics.xsph=0"], profile=True)
    phases = row["phases"]
    assert row["steps"] == 30
    assert {"rates (pair loop)", "integrate", "callback: watchdog",
            "writer: timeseries"} <= set(phases)
    assert 0.0 < sum(phases.values()) <= row["wall_s"]
    out = capsys.readouterr().out
    assert "| phase | wall (s) | share |" in out and "Numba threads, threading layer" in out


def test_threads_option_sets_numba_and_refuses_what_numba_cannot_have(capsys):
    import numba

    from sphwave.cli import main

    most = numba.config.NUMBA_NUM_THREADS
    assert main(["bench", "--dp", "0.05", "--steps", "1", "--threads", "1"]) == 0
    assert "1 Numba threads" in capsys.readouterr().out
    numba.set_num_threads(most)
    assert main(["bench", "--threads", str(most + 1)]) == 2
    err = capsys.readouterr().err
    assert f"--threads = {most + 1}" in err and f"between 1 and {most}" in err
