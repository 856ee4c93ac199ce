"""Bad input is refused before any computation, with a message naming the key."""

from pathlib import Path

import pytest

from sphwave.cli import main

CASE = Path(__file__).parents[1] / "cases" / "solitary_flume_short.toml"


@pytest.mark.parametrize(
    "override, key",
    [
        ("physics.viscosityy=laminar", "physics.viscosityy"),
        ("resolution.dp=abc", "resolution.dp"),
        ("resolution.dp=-0.01", "resolution.dp"),
        ("gauges.x=[6.0, 40.0]", "gauges.x"),
        ("gauges.x=[0.1, 6.0]", "gauges.x"),  # inside the piston's 0.16 m stroke
        ("physics.viscosity=turbulent", "physics.viscosity"),
    ],
)
def test_bad_input_is_refused_with_the_key(tmp_path, capsys, override, key):
    out = tmp_path / "run"
    assert main(["run", str(CASE), override, "--output", str(out), "-q"]) == 2
    err = capsys.readouterr().err
    assert key in err
    assert not out.exists()  # refused before anything was built or written


def test_unknown_key_in_file(tmp_path, capsys):
    case = tmp_path / "bad.toml"
    case.write_text(CASE.read_text().replace("[time]", "[time]\nends = 3.0"))
    assert main(["run", str(case), "--output", str(tmp_path / "o"), "-q"]) == 2
    assert "time.ends" in capsys.readouterr().err


def test_overrides_after_a_list_option_reach_the_scene(tmp_path, capsys):
    # `--positions B C key=value` must not read the override as a position
    out = tmp_path / "study"
    argv = ["study", "plate-positions", "--positions", "B", "resolution.dp=-0.01", "-o", str(out)]
    assert main(argv) == 2
    assert "resolution.dp" in capsys.readouterr().err
    assert not out.exists()


FLUME = str(CASE)
PLATELESS = FLUME  # the flume case has no [plate]


@pytest.mark.parametrize(
    "argv, named",
    [
        (["run", "nope.toml"], "nope.toml"),
        (["run", FLUME, "--end-time", "-1"], "--end-time"),
        (["validate", "{tmp}"], "not a sphwave run folder"),
        (["gauges", "{tmp}", "--x", "1", "--point", "1", "2", "3"], "--point"),
        (["gauges", "{tmp}", "--x", "1", "-o", "{tmp}/g.txt"], ".csv or .h5"),
        (["render", "{tmp}", "--xlim", "2", "1"], "--xlim"),
        (["render", "{tmp}", "--all", "-o", "{tmp}/a.png"], "--all"),
        (["render", "{tmp}", "--movie", "-o", "{tmp}/m.avi"], ".mp4 or .gif"),
        (["study", "plate-positions", "--case", PLATELESS, "-o", "{tmp}/s"], "[plate]"),
        (["study", "accuracy", FLUME, "gauges.x=[1.0]", "wavemaker.kind=none",
          "-o", "{tmp}/a"], "[wavemaker]"),
        (["bench", "--dp", "0.05", "physics.xspj=0"], "physics.xspj"),
        # issue 37: a ZeroDivisionError before the runs, and a log(1) divisor after them
        (["study", "accuracy", FLUME, "--ppd", "0", "10", "-o", "{tmp}/a"], "--ppd 0 10"),
        (["study", "accuracy", FLUME, "--ppd", "10", "10", "-o", "{tmp}/a"], "twice"),
        (["gauges", "{tmp}"], "--runup"),
        (["scenes", "--markdown", "-o", "{tmp}/no/such/scenes.md"], "existing folder"),
        (["run", FLUME, "-o", "{tmp}/afile"], "a file is there"),
        (["sweep", FLUME, "wavemaker.height=0.01,0.02", "-o", "{tmp}/afile"], "a file is there"),
        # issue 35: what a wave train's paddle cannot make, and a zone outside the flume
        (["run", FLUME, "wavemaker.kind=regular", "wavemaker.period=9", "-o", "{tmp}/r"],
         "wavemaker.period"),
        (["run", FLUME, "damping.start=99", "-o", "{tmp}/r"], "damping.start"),
        (["run", FLUME, "wavemaker.kind=irregular", "wavemaker.height=0", "-o", "{tmp}/r"],
         "wavemaker.height"),
        (["run", FLUME, "wavemaker.kind=irregular", "wavemaker.seed=1.5", "-o", "{tmp}/r"],
         "wavemaker.seed"),
        (["run", FLUME, "wavemaker.absorption=awas", "-o", "{tmp}/r"], "wavemaker.absorption"),
        (["waves", "{tmp}"], "not a sphwave run folder"),
    ],
)
def test_every_command_refuses_bad_input_with_status_2(tmp_path, capsys, argv, named):
    """One line on stderr that names what is wrong, status 2, and nothing written."""
    (tmp_path / "afile").write_text("kept")  # an output path where a file stands
    before = set(tmp_path.iterdir())
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert named in err and err.startswith("sphwave: error:") and "\n" not in err, err
    assert set(tmp_path.iterdir()) == before
    assert (tmp_path / "afile").read_text() == "kept"


def test_overrides_to_a_command_without_a_scene_are_refused(tmp_path, capsys):
    with pytest.raises(SystemExit) as stop:
        main(["validate", str(tmp_path), "time.end=3"])
    assert stop.value.code == 2
    assert "takes no scene overrides: time.end=3" in capsys.readouterr().err


def test_the_shipped_cases_are_found_from_any_folder(tmp_path, monkeypatch, capsys):
    """After `pip install`, `cases/NAME.toml` names the scene that comes with sphwave when
    there is no such file here; a missing one lists those that come with it."""
    from sphwave.scene import load_scene

    monkeypatch.chdir(tmp_path)
    assert load_scene("cases/solitary_plate.toml").name == "solitary_plate"
    assert main(["run", "cases/no_such.toml"]) == 2
    assert "cases/dam_break.toml" in capsys.readouterr().err


def test_each_study_has_its_own_flags(capsys):
    with pytest.raises(SystemExit):
        main(["study", "accuracy", "--positions", "B"])  # a flag of the other study
    assert "unrecognized arguments: --positions" in capsys.readouterr().err


@pytest.mark.parametrize("args, named", [
    (["--x", "0.1"], "--x 0.1: inside a solid"),  # the piston reaches 0.16 m
    (["--x", "18.01"], "--x 18.01: inside a solid"),
    (["--x", "6", "--point", "5", "-0.005"], "behind the bed's surface"),
    (["--x", "6", "--point", "18.004", "0.1"], "behind the end wall's surface"),
])
def test_gauges_inside_a_solid_are_refused(tmp_path, capsys, args, named):
    out = tmp_path / "run"
    assert main(["run", FLUME, "--max-steps", "3", "-q", "-o", str(out)]) == 0
    capsys.readouterr()
    assert main(["gauges", str(out), *args, "-o", str(tmp_path / "g.csv")]) == 2
    err = capsys.readouterr().err
    assert named in err, err
    assert not (tmp_path / "g.csv").exists()
