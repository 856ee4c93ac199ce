"""`sphwave bench` runs, reports what it measured, and refuses a bad override by name."""

import pytest

from sphwave.bench import run_benchmark
from sphwave.scene import SceneError


def test_bench_reports_throughput_and_memory(capsys):
    (row,) = run_benchmark([0.05], steps=3, overrides=["physics.xsph=0"])
    assert row["particles"] > 1000 and row["steps"] == 3
    assert row["particle_steps_per_s"] == pytest.approx(row["particles"] * 3 / row["wall_s"])
    assert row["peak_array_MiB"] > 0 and row["peak_rss_MiB"] > 0
    assert "particle-steps/s" in capsys.readouterr().out


def test_bench_refuses_an_unknown_key():
    with pytest.raises(SceneError, match="physics.xspj"):
        run_benchmark([0.05], steps=1, overrides=["physics.xspj=0"])
