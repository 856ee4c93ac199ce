"""One compiled code for every process (sphwave/jit.py, `parallel_loop`).

A `prange` loop compiled afresh computes, in the process that compiled it, differently in the
last bit from the same loop loaded from Numba's cache; on this scene the records of a run
that compiled and of its rerun parted within 480 steps (docs/notebook.md, 2026-12-17). Now a
parallel loop is compiled in a child process into the cache and every run loads it, so the
first run of a fresh installation is the same run as every later one.

The cache is emptied by pointing NUMBA_CACHE_DIR at a new, empty folder: Numba then finds no
cached kernel at all (neither sphwave's own __pycache__ entries nor any other), as in a fresh
clone."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from conftest import h5_datasets

# the scene of test_checkpoint.py: 2,968 particles, 480 steps
CASE = ["cases/solitary_flume_short.toml", "resolution.dp=0.05", "time.end=0.6"]
ROOT = Path(__file__).resolve().parent.parent


def sphwave(cache: Path, *args: str) -> None:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    done = subprocess.run([sys.executable, "-m", "sphwave.cli", *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr


def assert_same_records(a: Path, b: Path) -> None:
    da, db = h5_datasets(a / "timeseries.h5"), h5_datasets(b / "timeseries.h5")
    assert sorted(da) == sorted(db)
    for name in da:
        assert np.array_equal(da[name], db[name]), name


def test_a_fresh_compile_and_the_cache_run_the_same_code(tmp_path):
    cache = tmp_path / "numba-cache"
    cache.mkdir()
    sphwave(cache, "run", *CASE, "-q", "-o", str(tmp_path / "first"))  # compiles everything
    assert any(cache.rglob("*forces*_pair_loop*.nbi")), "the first run filled the cache"
    sphwave(cache, "run", *CASE, "-q", "-o", str(tmp_path / "second"))  # loads everything
    assert_same_records(tmp_path / "first", tmp_path / "second")

    # stopped after 200 steps, resumed in a new process: the first run's records again
    part = tmp_path / "resumed"
    sphwave(cache, "run", *CASE, "-q", "--max-steps", "200", "-o", str(part))
    sphwave(cache, "run", "--resume", str(part), "-q")
    assert_same_records(tmp_path / "first", part)
    assert h5_datasets(part / "timeseries.h5")["gauges/time"].size > 0


def test_a_child_that_cannot_compile_leaves_the_error_to_this_process():
    """A signature the loop cannot take: the child fails, says so, and returns False, so
    that Numba compiles here and raises its own typing error (jit._loading_through_child)."""
    from numba import types

    from sphwave.integrate import close_density
    from sphwave.jit import compile_in_child

    assert compile_in_child(close_density, (types.int64,)) is False
