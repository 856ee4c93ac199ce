"""Checkpoints and clean stops: a run killed (kill -9) or interrupted (SIGINT) and resumed
from its checkpoint ends exactly as the uninterrupted run, in every particle array and every
time-series dataset; a resumed run resumed again too.

Every run here is its own process. A fresh compile and the cache give the same bits, since
every process loads the parallel loops from Numba's cache (sphwave/jit.py; tested in
test_compiled_once.py), so no warm-up run is needed."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
from conftest import h5_datasets

from sphwave.cli import main
from sphwave.io.vtu import read_pvd, read_vtu

# 2,968 particles, 480 steps; a checkpoint after every step (output.checkpoint: wall time)
CASE = ["cases/solitary_flume_short.toml", "resolution.dp=0.05", "time.end=0.6",
        "output.checkpoint=0.001"]
ROOT = Path(__file__).resolve().parent.parent


def sphwave(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    done = subprocess.run([sys.executable, "-m", "sphwave.cli", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=600)
    assert not check or done.returncode == 0, done.stderr
    return done


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    out = tmp_path_factory.mktemp("whole")
    sphwave("run", *CASE, "-q", "-o", str(out))
    return out


def assert_same_run(a: Path, b: Path) -> None:
    da, db = h5_datasets(a / "timeseries.h5"), h5_datasets(b / "timeseries.h5")
    assert sorted(da) == sorted(db)
    for name in da:
        assert np.array_equal(da[name], db[name]), name
    snaps_a, snaps_b = read_pvd(a / "particles.pvd"), read_pvd(b / "particles.pvd")
    assert [t for t, _ in snaps_a] == [t for t, _ in snaps_b]
    for (_, pa), (_, pb) in zip(snaps_a, snaps_b, strict=True):
        va, vb = read_vtu(pa), read_vtu(pb)
        for field in ("pos", "vel", "rho", "pid"):
            assert np.array_equal(getattr(va, field), getattr(vb, field)), (pa, field)


def start(out: Path) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "sphwave.cli", "run", *CASE, "-q", "-o",
                             str(out)], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def wait_for_checkpoint(proc: subprocess.Popen, out: Path, steps: int) -> int:
    """Wait until the checkpoint holds at least `steps` steps; its step count."""
    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()
        try:
            with h5py.File(out / "checkpoint.h5", "r") as f:
                if f.attrs["steps"] >= steps:
                    return int(f.attrs["steps"])
        except (OSError, KeyError):
            pass
        time.sleep(0.02)
    raise AssertionError("no checkpoint within 2 minutes")


def test_killed_run_resumes_bit_for_bit(uninterrupted, tmp_path):
    step = int(np.random.default_rng(20).integers(20, 300))  # a seeded "random" step
    proc = start(tmp_path)
    wait_for_checkpoint(proc, tmp_path, step)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL
    sphwave("run", "--resume", str(tmp_path), "-q")
    assert_same_run(uninterrupted, tmp_path)


def test_interrupted_run_stops_cleanly_and_a_resumed_run_resumes_again(uninterrupted,
                                                                        tmp_path):
    proc = start(tmp_path)
    wait_for_checkpoint(proc, tmp_path, 40)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "stopped by SIGINT" in err and f"sphwave run --resume {tmp_path}" in err
    with h5py.File(tmp_path / "checkpoint.h5", "r") as f:
        stopped = int(f.attrs["steps"])
    assert 40 <= stopped < 480
    h5_datasets(tmp_path / "timeseries.h5")  # the outputs so far open in their readers
    read_pvd(tmp_path / "particles.pvd")
    # resumed for a few steps only, then resumed again to the end
    sphwave("run", "--resume", str(tmp_path), "-q", "--max-steps", str(stopped + 37))
    sphwave("run", "--resume", str(tmp_path), "-q")
    assert_same_run(uninterrupted, tmp_path)
    with h5py.File(tmp_path / "timeseries.h5", "r") as f:  # the last run began where the
        assert int(f.attrs["resumed_from_step"]) == stopped + 37  # one before it stopped


def test_a_resumed_runs_wall_time_counts_the_stepping_before_its_resume(tmp_path):
    """The checkpoint records the seconds of stepping so far; a resumed run adds its own, so
    its wall time (timeseries.h5, the done message, a sweep's row) is the whole run's, not
    the last segment's: 100+ steps before the stop, 37 after it."""
    proc = start(tmp_path)
    wait_for_checkpoint(proc, tmp_path, 100)
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=120)
    with h5py.File(tmp_path / "checkpoint.h5", "r") as f:
        before, stopped = float(f.attrs["wall_time_s"]), int(f.attrs["steps"])
    stopwatch = time.perf_counter()
    resumed = sphwave("run", "--resume", str(tmp_path), "-q", "--max-steps", str(stopped + 37))
    stopwatch = time.perf_counter() - stopwatch
    with h5py.File(tmp_path / "timeseries.h5", "r") as f:
        total = float(f.attrs["wall_time_s"])
    assert 0.0 < before < total < before + stopwatch
    assert "with the run before its resume" in resumed.stderr


def test_resume_refuses_a_folder_without_a_checkpoint_and_a_case_beside_it(tmp_path, capsys):
    assert main(["run", "--resume", str(tmp_path)]) == 2
    assert "no checkpoint.h5 there" in capsys.readouterr().err
    assert main(["run", "cases/dam_break.toml", "--resume", str(tmp_path)]) == 2
    assert "give no CASE" in capsys.readouterr().err


def test_sigterm_stops_cleanly_with_status_143_and_resumes(uninterrupted, tmp_path):
    proc = start(tmp_path)
    wait_for_checkpoint(proc, tmp_path, 60)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143, err
    assert "stopped by SIGTERM" in err
    sphwave("run", "--resume", str(tmp_path), "-q")
    assert_same_run(uninterrupted, tmp_path)


def test_the_watchdogs_last_good_state_survives_a_checkpoint(tmp_path):
    """A resumed run that trips reports the same last good state as the run would have."""
    from sphwave.checkpoint import NAME, restore
    from sphwave.run import make_simulation
    from sphwave.scene import load_scene

    scene = load_scene(CASE[0], CASE[1:])
    sim = make_simulation(scene, tmp_path, max_steps=25, progress=False)
    sim.run()
    t, step, particles, press = sim.callbacks["watchdog"].last_good
    again = make_simulation(scene, tmp_path, progress=False, resume=True)
    assert (tmp_path / NAME).exists() and again.steps == 25
    t2, step2, particles2, press2 = again.callbacks["watchdog"].last_good
    assert (t2, step2) == (t, step) and step == 20  # (it checks every 10 steps)
    assert np.array_equal(press2, press)
    for name, value in vars(particles).items():
        assert np.array_equal(getattr(particles2, name), value), name
    restore(again, tmp_path / NAME)  # (restoring twice is harmless)
