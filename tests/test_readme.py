"""Every `sphwave ...` command in the README's fenced blocks runs as written, in order, in a
fresh folder. The long ones are cut short the way a user would try them: `run` at a coarse
spacing and to 6.5 s, studies and sweeps with a tiny `time.end`, the bench with few steps; the
commands that read a run's outputs (render, gauges, validate) run unchanged on what the
commands before them wrote, and a run whose folder no later command names only starts."""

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
    # a run no later command reads: that it starts and writes its files is all there is
    "run, unread": ["resolution.dp=0.025", "time.end=0.2", "output.interval=0.1"],
    "sweep": ["time.end=0.004", "output.interval=0.002"],
    "study": ["time.end=0.004", "output.interval=0.002"],
    "bench": ["--steps", "3", "--dp", "0.04"],
    # one paddle period as it passes each gauge (the run below ends at 5.5 s)
    "waves": ["--periods", "0", "1"],
}
# a case's own shortening, after the subcommand's: the regular wave at 6 particles per
# depth to 5.5 s (1,008 fluid particles, seconds), when its wave reaches 4.47 m at 3.85 s
SHORTER_CASE = {"regular_wave": ["resolution.dp=0.05", "time.end=5.5", "output.interval=1"]}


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


def output_read_later(commands: list[list[str]], i: int) -> bool:
    """Whether a command after the i-th names the folder the i-th writes (its -o, or the
    default outputs/<case name>)."""
    args = commands[i]
    out = args[args.index("-o") + 1] if "-o" in args else f"outputs/{Path(args[1]).stem}"
    return any(out in word for later in commands[i + 1:] for word in later)


def test_every_readme_command_runs(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("PYVISTA_OFF_SCREEN", "true")
    commands = readme_commands()
    for i, args in enumerate(commands):
        kind = args[0]
        if kind == "run" and not output_read_later(commands, i):
            kind = "run, unread"
        extra = SHORTER.get(kind, []) + [w for case, more in SHORTER_CASE.items()
                                         if any(case in a for a in args) for w in more]
        code = main([*args, *extra])
        out = capsys.readouterr()
        assert code == 0, f"sphwave {shlex.join(args)} -> {code}\n{out.err[-2000:]}"


@pytest.mark.parametrize("path", ["docs/scenes.md", "docs/method.md", "docs/validation.md",
                                  "docs/developing.md", "docs/notebook.md"])
def test_the_readme_links_exist(path):
    assert f"({path})" in README.read_text(encoding="utf-8")
    assert (README.parent / path).is_file()
