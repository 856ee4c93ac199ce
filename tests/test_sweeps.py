"""Studies and sweeps on Dask: the same table wherever the runs ran, a killed worker's run
retried, an interrupted sweep resumed without running its finished runs again.

Tables made in this test process and in workers are equal to the last bit because every
process loads the parallel loops from Numba's cache (sphwave/jit.py, test_compiled_once.py).
"""

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

pytest.importorskip("dask.distributed")

TINY_PLATE = ('name = "p"\n[domain]\nlength = 2.5\n[resolution]\ndp = 0.025\n'
              '[wavemaker]\nheight = 0.03\n[time]\nend = 0.5\n[gauges]\n'
              'x = [0.8, 1.4, 2.0]\n[plate]\nstart = 1.0\nlength = 0.8\n'
              'thickness = 0.04\n[output]\nvtu = false\n')
TINY_FLUME = ('name = "f"\n[domain]\nlength = 2.4\n[resolution]\ndp = 0.04\n'
              '[wavemaker]\nheight = 0.03\n[time]\nend = 3.0\n[gauges]\nx = [1.0, 1.5]\n'
              '[output]\nvtu = false\ncheckpoint = 0\n')


def sphwave(*args, check=True, **kw) -> subprocess.CompletedProcess:
    env = {**os.environ, "NUMBA_NUM_THREADS": "2"}
    out = subprocess.run([sys.executable, "-m", "sphwave.cli", *map(str, args)], env=env,
                         capture_output=True, text=True, **kw)
    if check:
        assert out.returncode == 0, out.stderr
    return out


def without_wall_time(path: Path) -> list[dict]:
    """A table's rows without wall_s, the one column that depends on where a run ran."""
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in json.loads(path.read_text())]


@pytest.fixture(scope="module")
def plate_case(tmp_path_factory):
    root = tmp_path_factory.mktemp("dask")
    case = root / "plate.toml"
    case.write_text(TINY_PLATE)
    return case


def test_two_workers_give_the_sequential_table(plate_case, tmp_path):
    """Positions A and B (8 ppd, about 700 steps each): in turn with 2 Numba threads, and on a
    local cluster of 2 workers with 1 thread each. Every column but the wall time is equal
    to the last bit (JSON keeps every digit of a float)."""
    seq, par = tmp_path / "seq", tmp_path / "par"
    sphwave("study", "plate-positions", "--case", plate_case, "--positions", "A", "B", "-q",
            "-o", seq)
    out = sphwave("study", "plate-positions", "--case", plate_case, "--positions", "A", "B",
                  "--workers", "2", "-o", par)
    rows = without_wall_time(par / "study.json")
    assert [r["status"] for r in rows] == ["ok", "ok"]
    assert rows == without_wall_time(seq / "study.json")
    for pos in "AB":
        log = (par / pos / "run.log").read_text()
        assert "1 Numba threads" in log and " ok: t = 0.5 s" in log
    assert "study: 2/2 done, 0 running, 0 left" in out.stderr  # the study's own line
    assert "particle-steps/s" not in out.stderr  # no run's progress line


def test_a_killed_worker_s_run_is_retried(plate_case, tmp_path):
    """A worker is killed (SIGKILL) as soon as it starts position A: Dask gives the run to a
    worker again, the study completes, and A's log shows two starts in two processes."""
    from dask.distributed import LocalCluster

    from sphwave.scene import load_scene
    from sphwave.studies.plate_positions import plate_positions

    scene = load_scene(plate_case)
    out = tmp_path / "study"
    result = {}
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        def study():
            result["rows"] = plate_positions(scene, out, ("A", "B"), progress=False,
                                             scheduler=cluster.scheduler_address, threads=1)

        thread = threading.Thread(target=study)
        thread.start()
        log = out / "A" / "run.log"
        deadline = time.monotonic() + 120
        while not (log.exists() and "start: pid" in log.read_text()):
            assert time.monotonic() < deadline, "run A never started"
            time.sleep(0.01)
        pid = int(log.read_text().split("start: pid ")[1].split()[0])
        os.kill(pid, signal.SIGKILL)
        thread.join(timeout=300)
    assert not thread.is_alive()
    starts = [line for line in log.read_text().splitlines() if " start: pid " in line]
    assert len(starts) == 2 and f"pid {pid} " in starts[0] and f"pid {pid} " not in starts[1]
    rows = result["rows"]
    assert [(r["position"], r["status"], r["t_end"]) for r in rows] == [
        ("A", "ok", 0.5), ("B", "ok", 0.5)]


def test_an_interrupted_sweep_resumes_without_rerunning_finished_runs(tmp_path):
    """SIGINT during the second of three runs: exit status 130, the second run's checkpoint
    written. Run again: the first run's files are not touched (modification times), the
    second goes on from its checkpoint, and the table equals an uninterrupted sweep's."""
    case = tmp_path / "flume.toml"
    case.write_text(TINY_FLUME)
    axis = "wavemaker.height=0.02,0.025,0.03"
    out = tmp_path / "sweep"
    env = {**os.environ, "NUMBA_NUM_THREADS": "2"}
    proc = subprocess.Popen([sys.executable, "-m", "sphwave.cli", "sweep", str(case), axis,
                             "-q", "-o", str(out)], env=env, stderr=subprocess.PIPE, text=True)
    first, second = out / "wavemaker.height=0.02", out / "wavemaker.height=0.025"
    deadline = time.monotonic() + 120
    while not (second / "timeseries.h5").exists():  # the second run has begun stepping
        assert time.monotonic() < deadline and proc.poll() is None, "no second run"
        time.sleep(0.01)
    time.sleep(0.3)
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=120) == 130, proc.stderr.read()
    assert "run the same command again" in proc.stderr.read()
    assert (second / "checkpoint.h5").exists() and not (second / "result.json").exists()
    stamps = {p.name: p.stat().st_mtime_ns for p in first.iterdir()}

    sphwave("sweep", case, axis, "-q", "-o", out)
    assert {p.name: p.stat().st_mtime_ns for p in first.iterdir()} == stamps
    assert "resuming from checkpoint.h5" in (second / "run.log").read_text()
    sphwave("sweep", case, axis, "-q", "-o", tmp_path / "straight")
    rows = without_wall_time(out / "sweep.json")
    assert [r["wavemaker.height"] for r in rows] == [0.02, 0.025, 0.03]
    assert rows == without_wall_time(tmp_path / "straight" / "sweep.json")
    assert (out / "sweep.png").stat().st_size > 0


def test_sweep_combinations_and_bad_values(tmp_path):
    from sphwave.scene import SceneError
    from sphwave.studies.sweep import combinations, folder_name, parse_axes, sweep_specs

    axes = parse_axes(["wavemaker.height=0.01,0.02", "gauges.x=[1.0,2.0],[1.5]"])
    assert axes["gauges.x"] == ["[1.0,2.0]", "[1.5]"]
    assert len(combinations(axes)) == 4
    assert combinations(axes, zip_lists=True) == [
        {"wavemaker.height": "0.01", "gauges.x": "[1.0,2.0]"},
        {"wavemaker.height": "0.02", "gauges.x": "[1.5]"}]
    assert folder_name({"gauges.x": "[1.0,2.0]"}) == "gauges.x=_1.0_2.0_"
    with pytest.raises(SceneError, match="equally long"):
        combinations(parse_axes(["a.b=1,2", "c.d=1"]), zip_lists=True)
    case = tmp_path / "flume.toml"
    case.write_text(TINY_FLUME)
    with pytest.raises(SceneError, match="wavemaker.height"):  # refused before any run
        sweep_specs(case, parse_axes(["wavemaker.height=0.02,-1"]), tmp_path / "s")
    assert not (tmp_path / "s").exists()


def test_the_readme_s_slurm_cluster_runs_one_thread_per_worker():
    """As far as this machine goes without SLURM: the README's dask-jobqueue cluster writes a
    job script whose eight workers each have one thread (one run, cores / 8 Numba threads)."""
    jobqueue = pytest.importorskip("dask_jobqueue")
    with jobqueue.SLURMCluster(cores=8, processes=8, memory="16GB") as cluster:
        script = cluster.job_script()
    assert "#SBATCH" in script and "--nthreads 1" in script and "--nworkers 8" in script


def test_the_plot_takes_a_fixed_override_whose_value_is_a_list(tmp_path):
    """Issue 37: `sweep ... wavemaker.height=0.01,0.02 "gauges.x=[1.0,2.0]"` ended in a
    TypeError (a list cannot key the plot's groups) after both runs."""
    from sphwave.studies.sweep import plot_sweep

    rows = [{"wavemaker.height": h, "gauges.x": [1.0, 2.0], "crest": 0.9 * h}
            for h in (0.01, 0.02)]
    path = tmp_path / "sweep.png"
    plot_sweep(rows, ["wavemaker.height", "gauges.x"], "crest", path)
    assert path.stat().st_size > 1000


def test_the_plot_metric_is_checked_before_the_runs_against_what_they_make(tmp_path, capsys):
    """Issue 37: an unknown --plot metric is refused before the first run (no folder made);
    and `metric_names`, which refuses it, lists exactly the metric columns a sweep makes."""
    from sphwave.cli import main
    from sphwave.scene import load_scene
    from sphwave.studies.sweep import metric_names

    case = tmp_path / "plate.toml"
    case.write_text(TINY_PLATE.replace("end = 0.5", "end = 0.2"))
    out = tmp_path / "sw"
    assert main(["sweep", str(case), "wavemaker.height=0.02,0.03", "--plot", "crest_x0.8",
                 "-q", "-o", str(out)]) == 2
    assert "sweep --plot crest_x0.8" in capsys.readouterr().err and not out.exists()
    assert main(["sweep", str(case), "wavemaker.height=0.02,0.03", "--plot",
                 "peak_force_N_per_m", "-q", "-o", str(out)]) == 0
    rows = json.loads((out / "sweep.json").read_text())
    standard = {"wavemaker.height", "status", "message", "particles", "steps", "t_end",
                "wall_s"}
    made = {k for r in rows for k in r} - standard
    assert made == set(metric_names(load_scene(case)))
