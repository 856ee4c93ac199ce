"""Every `sphwave ...` command in the README's fenced blocks runs as written, in order, in a
fresh folder. The long ones are cut short the way a user would try them: `run` at a coarse
spacing and to 6.5 s, studies and sweeps with a tiny `time.end`, the bench with few steps; the
commands that read a run's outputs (render, gauges, validate) run unchanged on what the
commands before them wrote."""

import re
import shlex
from pathlib import Path

import pytest

from sphwave.cli import main

README = Path(__file__).resolve().parent.parent / "README.md"

SHORTER = {  # what makes each subcommand take seconds instead of minutes
    # 8 particles per depth, to 6.5 s: the crest passes the first gauge (6 m) at 5.7 s, so
    # that `validate` has a wave to compare (at 5 ppd the fluid under the plate sinks into the
    # bed and the watchdog stops the run); about 30 s a run
    "run": ["resolution.dp=0.025", "time.end=6.5", "output.interval=0.5"],
    "sweep": ["time.end=0.004", "output.interval=0.002"],
    "study": ["time.end=0.004", "output.interval=0.002"],
    "bench": ["--steps", "3", "--dp", "0.04"],
}


def readme_commands() -> list[list[str]]:
    """The `sphwave` command lines of the README's ```bash blocks (comments removed,
    backslash continuations joined), as argument lists without the program name."""
    text = README.read_text(encoding="utf-8")
    commands = []
    for block in re.findall(r"```bash\n(.*?)```", text, flags=re.S):
        for line in block.replace("\\\n", " ").splitlines():
            for part in line.split("&&"):
                words = shlex.split(part, comments=True)
                if words[:1] == ["sphwave"]:
                    commands.append(words[1:])
    return commands


def test_the_readme_has_the_tour():
    names = [c[0] for c in readme_commands()]
    assert {"run", "render", "gauges", "validate", "sweep", "study"} <= set(names)


def test_every_readme_command_runs(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("PYVISTA_OFF_SCREEN", "true")
    for args in readme_commands():
        extra = SHORTER.get(args[0], [])
        code = main([*args, *extra])
        out = capsys.readouterr()
        assert code == 0, f"sphwave {shlex.join(args)} -> {code}\n{out.err[-2000:]}"


@pytest.mark.parametrize("path", ["docs/scenes.md", "docs/method.md", "docs/validation.md",
                                  "docs/developing.md", "docs/notebook.md"])
def test_the_readme_links_exist(path):
    assert f"({path})" in README.read_text(encoding="utf-8")
    assert (README.parent / path).is_file()
