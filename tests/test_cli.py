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
