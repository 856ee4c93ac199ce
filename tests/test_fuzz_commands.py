"""Fuzzing every subcommand in-process (issue 37): 330 argument lists built by a seeded
generator from each parser's own options (argparse's actions: their types, choices and
counts), with wrong types, missing and extra values, degenerate numbers, and paths that do
not exist, are files, are empty folders, or are real run folders. Each must end with a
documented exit status (0 done, 2 bad input, 3 the watchdog) and, for a status-2 refusal of
ours, one `sphwave: error:` line that names what was given (an option, a key, a value or a
path from the command line) or, when something is missing, what to give; argparse's own
refusals exit 2 through SystemExit. An exception escaping `main` fails the case with its
number (`CASES[k]`) to reproduce it.

What would run for long is kept small, not left out: every scene is a 1 m flume at dp = 0.05
(80 fluid particles) to 0.05 s, `run` gets --max-steps 3, `bench` few steps, `report` only
--analyse-only, `--workers` only values that are refused (a local cluster takes seconds to
start), and `--scheduler` an address where nothing listens, with a 0.5 s timeout."""

from __future__ import annotations

import argparse
import random
import re

import pytest
import tomli_w

from sphwave.cli import build_parser, main

SEED = 20261217
N_CASES = 330

FLUME = {"name": "fc", "domain": {"length": 1.0, "height": 0.4, "depth": 0.2},
         "resolution": {"dp": 0.05}, "wavemaker": {"height": 0.02},
         "gauges": {"x": [0.3, 0.6], "interval": 0.01}, "time": {"end": 0.05},
         "output": {"interval": 0.01}}
PLATE = {**FLUME, "name": "fc_plate", "domain": {"length": 1.5, "height": 0.4, "depth": 0.2},
         "plate": {"position": "B", "start": 0.5, "length": 0.5}, "gauges": {"x": [0.3, 0.75]}}
TRAIN = {**FLUME, "name": "fc_train", "domain": {"length": 2.0, "height": 0.4, "depth": 0.2},
         "wavemaker": {"kind": "regular", "height": 0.02, "period": 1.0},
         "damping": {"start": 1.2}, "gauges": {"x": [0.5, 0.6, 0.7]}, "time": {"end": 0.1}}

# the values an option of each kind may get; "{...}" are the fixture's paths
NUMBERS = ["1", "0", "-1", "abc", "1e400", "nan", "2.5", "0.3", ""]
INTEGERS = ["3", "0", "-2", "x", "1.5", "1"]
PATHS = ["{missing}", "{file}", "{empty}", "{run}", "{train}", "{new}", "{new}/a.png",
         "{new}/a.csv", "{run}/x.foo", "{missing}/deep/a.md"]
CASES_ = ["{flume}", "{plate}", "{trainscene}", "{missing}.toml", "{file}", "{empty}"]
OVERRIDES = ["time.end=0.02", "resolution.dp=abc", "wavemaker.height=0.01,0.02",
             "gauges.x=[0.3]", "nope.key=1", "time.end=0.02,0.03", "wavemaker.kind=none",
             "resolution.dp=0.05,0.1", "plate.position=A,E", "damping.start=9"]
SAFE = {  # options whose values are kept small (they size a run)
    "--steps": ["2", "0", "-1", "x"], "--dp": ["0.05", "0", "-1", "abc", "0.1"],
    "--ppd": ["4", "4 5", "0", "5 5", "-1", "x"], "--workers": ["0", "-1", "x"],
    "--scheduler": ["tcp://127.0.0.1:9", "nonsense", ""], "--max-steps": ["3", "0", "-1", "x"],
    "--threads": ["1", "0", "999", "x"], "--end-time": ["0.01", "0", "-1", "x", "1e300"],
    "--plot": ["crest_over_H_x0.3", "nope", "celerity"],
    "--only": ["still", "bogus", "trains speed"],
}
NEVER = {"--docs", "--help", "-h"}  # --docs writes into the checkout's docs/


def subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    """Every leaf subcommand ("study accuracy" included) and its parser."""
    out = {}
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                inner = subcommands(sub)
                out.update({f"{name} {k}": v for k, v in inner.items()} if inner
                           else {name: sub})
    return out


def values_for(rng: random.Random, action: argparse.Action) -> list[str]:
    """Values for one option or positional, often wrong."""
    name = action.option_strings[-1] if action.option_strings else action.dest
    if action.nargs == 0:
        return []
    if name in SAFE:
        pool = SAFE[name]
    elif action.choices:
        pool = [*map(str, action.choices), "bogus"]
    elif action.type is float:
        pool = NUMBERS
    elif action.type is int:
        pool = INTEGERS
    elif action.dest in ("case",):
        pool = CASES_
    elif action.dest == "overrides":
        pool = OVERRIDES
    else:
        pool = PATHS
    count = {None: 1, "?": rng.choice([0, 1]), "*": rng.choice([0, 1, 2]),
             "+": rng.choice([0, 1, 2, 3])}.get(action.nargs, action.nargs)
    if isinstance(count, int) and rng.random() < 0.15:  # a value too few or too many
        count = max(0, count + rng.choice([-1, 1]))
    return [w for _ in range(count) for w in rng.choice(pool).split()]


def generate(rng: random.Random, command: str, parser: argparse.ArgumentParser) -> list[str]:
    argv = command.split()
    positionals = [a for a in parser._actions if not a.option_strings]
    options = [a for a in parser._actions if a.option_strings
               and not NEVER & set(a.option_strings)]
    for action in positionals:
        if rng.random() < 0.9:  # now and then one is left out
            argv += values_for(rng, action)
    for action in rng.sample(options, k=min(len(options), rng.choice([0, 1, 2, 3]))):
        argv += [rng.choice(action.option_strings), *values_for(rng, action)]
    if rng.random() < 0.05:
        argv.append("--unknown-flag")
    if command == "run" and "--max-steps" not in argv:
        argv += ["--max-steps", "3"]
    if command == "bench":
        argv += [] if "--case" in argv else ["--case", "{flume}"]
        argv += [] if "--dp" in argv else ["--dp", "0.05"]
        argv += [] if "--steps" in argv else ["--steps", "2"]
    if command == "report":
        argv.append("--analyse-only")
    if command == "study plate-positions" and "--case" not in argv:
        argv += ["--case", "{plate}"]
    if command == "study accuracy" and not set(CASES_) & set(argv):  # not the default case
        argv.insert(2, "{flume}")
    if command in ("run", "sweep", "study accuracy", "study plate-positions", "report"):
        argv += ["-q"]
    return argv


rng = random.Random(SEED)
COMMANDS = subcommands(build_parser())
CASES = [generate(rng, cmd, COMMANDS[cmd])
         for cmd in (rng.choice(sorted(COMMANDS)) for _ in range(N_CASES))]


OUTCOMES: dict[int, str] = {}  # how each case ended (the last test prints the tally)


@pytest.fixture(scope="module")
def places(tmp_path_factory) -> dict[str, str]:
    """The paths the cases name: scene files, a finished run, a wave-train run, a file, an
    empty folder."""
    root = tmp_path_factory.mktemp("fuzz_commands")
    paths = {}
    for name, scene in (("flume", FLUME), ("plate", PLATE), ("trainscene", TRAIN)):
        (root / f"{name}.toml").write_text(tomli_w.dumps(scene))
        paths[name] = str(root / f"{name}.toml")
    assert main(["run", paths["flume"], "-q", "-o", str(root / "run")]) == 0
    assert main(["run", paths["trainscene"], "-q", "-o", str(root / "train")]) == 0
    (root / "file").write_text("not a folder")
    (root / "empty").mkdir()
    paths |= {"run": str(root / "run"), "train": str(root / "train"), "file": str(root / "file"),
              "empty": str(root / "empty"), "missing": str(root / "missing")}
    return paths


@pytest.mark.parametrize("k", range(N_CASES))
def test_every_command_refuses_clearly_or_works(k, places, tmp_path, capsys, monkeypatch):
    from sphwave.studies import executors

    monkeypatch.setattr(executors, "CONNECT_TIMEOUT", 0.5)
    monkeypatch.chdir(tmp_path)  # default outputs/ land here, not in the checkout
    argv = [a.format(**places, new=str(tmp_path / "new")) for a in CASES[k]]
    try:
        status = main(argv)
    except SystemExit as stop:  # argparse's own refusals (and --version)
        assert stop.code in (0, 2), (k, argv, stop.code)
        OUTCOMES[k] = f"argparse {stop.code}"
        return
    except Exception as exc:
        pytest.fail(f"CASES[{k}] {argv}: {type(exc).__name__}: {exc}")
    err = capsys.readouterr().err.strip().splitlines()
    OUTCOMES[k] = f"status {status}"
    assert status in (0, 2, 3), (k, argv, status, err)
    if status == 2:
        errors = [line for line in err if line.startswith("sphwave: error:")]
        assert len(errors) == 1, (k, argv, err)
        given = [a.split("=")[0] for a in argv[1:] if len(a) > 1] + argv[1:]
        names_given = any(g in errors[0] for g in given if g not in ("-q", "--quiet"))
        # a refusal for what is missing names what to give instead
        asks = re.search(r"\bgive\b|name at least", errors[0]) is not None
        assert names_given or asks, (k, argv, errors[0])


def test_the_cases_reach_past_the_parser():
    """Most cases get through argparse to sphwave's own checks, and some run to the end:
    a fuzzer that only met argparse would test nothing of ours (the tally of this run's
    cases above; skipped when they did not run in this session)."""
    if len(OUTCOMES) < N_CASES:
        pytest.skip("the cases above did not all run in this session")
    tally = {o: list(OUTCOMES.values()).count(o) for o in set(OUTCOMES.values())}
    print(tally)
    assert tally.get("status 0", 0) >= 30 and tally.get("status 2", 0) >= 100, tally
