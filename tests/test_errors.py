"""Bad input ends in one clear line and exit status 2, never a traceback: post-processing on
folders that are empty, incomplete or from runs that stopped early, a scene too large for the
machine, and the command line's own options."""

from __future__ import annotations

import shutil

import h5py
import pytest

from sphwave.cli import main

SHORT = ["cases/solitary_flume_short.toml", "resolution.dp=0.05", "-q"]


@pytest.fixture(scope="module")
def early(tmp_path_factory):
    """A run stopped after 40 steps, long before the wave reaches any gauge."""
    out = tmp_path_factory.mktemp("early")
    assert main(["run", *SHORT, "--max-steps", "40", "-o", str(out)]) == 0
    return out


def error_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert err and err[-1].startswith("sphwave: error: "), err
    assert "Traceback" not in "\n".join(err)
    return err[-1]


def test_validate_a_run_the_wave_has_not_reached_yet(early, capsys):
    assert main(["validate", str(early)]) == 2
    assert "has not passed any gauge" in error_line(capsys)


@pytest.mark.parametrize("damage, says", [
    ("empty", "no scene.resolved.toml"),
    ("no_h5", "no timeseries.h5"),
    ("truncated_h5", "timeseries.h5 is not readable"),
    ("no_gauges", "has no gauges"),
    ("missing", "no such folder"),
])
def test_validate_a_damaged_folder(early, tmp_path, capsys, damage, says):
    out = tmp_path / "run"
    if damage != "missing":
        shutil.copytree(early, out)
    if damage == "empty":
        shutil.rmtree(out)
        out.mkdir()
    elif damage == "no_h5":
        (out / "timeseries.h5").unlink()
    elif damage == "truncated_h5":
        data = (out / "timeseries.h5").read_bytes()
        (out / "timeseries.h5").write_bytes(data[: len(data) // 3])
    elif damage == "no_gauges":
        with h5py.File(out / "timeseries.h5", "a") as f:
            del f["gauges"]
    assert main(["validate", str(out)]) == 2
    assert says in error_line(capsys)


def test_a_scene_too_large_for_the_machine_is_refused_before_allocating(capsys):
    assert main(["run", "cases/solitary_plate.toml", "resolution.dp=1e-5"]) == 2
    line = error_line(capsys)
    assert "resolution.dp = 1e-05" in line and "GiB" in line and "particles" in line


def test_version_and_exit_statuses_are_documented(capsys):
    with pytest.raises(SystemExit) as done:
        main(["--version"])
    assert done.value.code == 0 and capsys.readouterr().out.startswith("sphwave ")
    with pytest.raises(SystemExit):
        main(["--help"])
    help_text = capsys.readouterr().out
    assert "exit status" in help_text and "130" in help_text and "--resume" in help_text


@pytest.mark.parametrize("command", [["gauges", "--x", "6"], ["render"]])
@pytest.mark.parametrize("damage, says", [("truncated_vtu", "not a readable VTU file"),
                                          ("no_pvd", "no particles.pvd")])
def test_post_processing_a_damaged_series(early, tmp_path, capsys, command, damage, says):
    out = tmp_path / "run"
    shutil.copytree(early, out)
    if damage == "truncated_vtu":
        vtu = sorted(out.glob("particles_*.vtu"))[-1]
        vtu.write_bytes(vtu.read_bytes()[:3000])
    else:
        (out / "particles.pvd").unlink()
    assert main([command[0], str(out), *command[1:]]) == 2
    assert says in error_line(capsys)


def test_a_tait_exponent_that_leaves_the_plate_s_upper_rows_no_density_is_refused(tmp_path,
                                                                                   capsys):
    """The plate at D extrapolates hydrostatic suction into its rows 0.05 m above the water
    (490 Pa); the Tait EOS has no density below p = -B = -c0^2 rho0 / gamma, so gamma above
    c0^2 rho0 / 490 Pa = 400 is refused, naming the key and its bound, before anything is
    written; just below it the scene builds and steps."""
    out = tmp_path / "out"
    assert main(["run", "cases/solitary_plate.toml", "plate.position=D", "fluid.gamma=7000",
                 "-q", "-o", str(out)]) == 2
    line = error_line(capsys)
    assert "fluid.gamma = 7000" in line and "allowed: fluid.gamma below 400" in line
    assert not out.exists() or not any(out.iterdir())
    assert main(["run", "cases/solitary_plate.toml", "plate.position=D", "fluid.gamma=399",
                 "-q", "-o", str(out), "--max-steps", "1"]) == 0
