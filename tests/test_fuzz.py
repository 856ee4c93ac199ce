"""Fuzzing the scene schema through the command line, in-process: 240 scenes built by a seeded
generator from small legal bases (a flume, a plate, a dam break, a beach, a regular wave
train into a damping zone) with wrong types, out-of-range and extreme-but-legal values,
unknown keys, missing sections and random overrides. Each must be refused with exit
status 2 and one line naming a key, or run 3 steps (exit 0, or 3 if the watchdog stops it)
and leave outputs their readers open. A traceback fails the test, with the case's number
to reproduce it (`CASES[k]`)."""

from __future__ import annotations

import copy
import random
import re
from dataclasses import fields

import h5py
import pytest
import tomli_w

from sphwave.cli import main
from sphwave.io.vtu import read_pvd
from sphwave.scene import Scene

SEED = 20261216
N_CASES = 240

BASES = {
    "flume": {"name": "fz", "domain": {"length": 1.0, "height": 0.4, "depth": 0.2},
              "resolution": {"dp": 0.05}, "wavemaker": {"height": 0.02},
              "gauges": {"x": [0.3, 0.6], "interval": 0.01}, "time": {"end": 0.05},
              "output": {"interval": 0.01}},
    "plate": {"name": "fz_plate", "domain": {"length": 1.5, "height": 0.4, "depth": 0.2},
              "resolution": {"dp": 0.05}, "wavemaker": {"height": 0.02},
              "plate": {"position": "B", "start": 0.5, "length": 0.5},
              "gauges": {"x": [0.3, 0.75]}, "time": {"end": 0.05}},
    "dam": {"name": "fz_dam", "domain": {"length": 0.6, "height": 0.45, "depth": 0.3},
            "column": {"width": 0.15}, "resolution": {"dp": 0.025},
            "physics": {"viscosity": "artificial", "density_filter": "none", "xsph": 0.0,
                        "density_diffusion": "molteni", "boundary": "dbc"},
            "wavemaker": {"kind": "none"}, "time": {"end": 0.05}},
    "train": {"name": "fz_train", "domain": {"length": 2.0, "height": 0.4, "depth": 0.2},
              "resolution": {"dp": 0.05}, "damping": {"start": 1.2, "strength": 10.0},
              "wavemaker": {"kind": "regular", "height": 0.02, "period": 1.0, "order": 2},
              "gauges": {"x": [0.5, 1.0]}, "time": {"end": 0.05}},
    "beach": {"name": "fz_beach", "domain": {"length": 3.0, "height": 0.35, "depth": 0.2},
              "bed": {"profile": [[0.0, 0.0], [1.5, 0.0], [3.0, 0.3]]},
              "resolution": {"dp": 0.05}, "wavemaker": {"height": 0.02},
              "physics": {"viscosity": "laminar+artificial", "alpha": 0.01,
                          "wall_repulsion": "lennard_jones"},
              "gauges": {"x": [1.0]}, "time": {"end": 0.05}},
}

# keys whose legal changes would compile new variants of the loops (minutes in a cold cache):
# the fuzzer gives them only illegal values
CHOICES = {"kernel", "viscosity", "density_filter", "density_diffusion", "boundary",
           "wall_repulsion", "plate_repulsion", "density_update", "kind", "xsph", "vtu"}
BAD_VALUES = ["abc", "", True, [], {}, [1, 2], -1, 0, -1e-9, 1e300, float("nan"),
              float("inf"), 10**12, "A", "0.1"]


def schema() -> dict[str, list[str]]:
    return {f.name: [g.name for g in fields(f.metadata["section"])]
            for f in fields(Scene) if f.metadata.get("section")}


def extreme(rng: random.Random, section: str, key: str, value):
    """A legal-looking extreme value for a numeric key (the scene decides if it is legal)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return rng.choice(BAD_VALUES)
    return rng.choice([value * 1e-3, value * 0.5, value * 2.0, value * 1e3, value + 1e-12,
                       0.0, -value])


def mutate(rng: random.Random, scene: dict) -> tuple[dict, list[str]]:
    """One random change to `scene` (a dict) and random command-line overrides."""
    scene = copy.deepcopy(scene)
    sections = schema()
    overrides: list[str] = []
    what = rng.choice(["bad", "bad", "extreme", "extreme", "unknown", "drop", "override",
                       "dp", "gauge", "plate"])
    section = rng.choice(sorted(sections))
    key = rng.choice(sections[section])
    table = scene.setdefault(section, {})
    if what == "bad":
        table[key] = rng.choice(BAD_VALUES)
    elif what == "extreme" and key not in CHOICES:
        from sphwave.scene import Scene as S

        default = getattr(getattr(S(), section, None) or _section_default(section), key)
        table[key] = extreme(rng, section, key, table.get(key, default))
    elif what == "unknown":
        table[rng.choice(["dpp", "lenght", "x0", "Depth"])] = 1.0
    elif what == "drop":
        scene.pop(rng.choice(sorted(scene)), None)
    elif what == "override":
        value = rng.choice(["1e-3", "abc", "[1,2]", "true", "-5", "0", "1e400", "B", "2.0"])
        overrides.append(f"{section}.{key}={value}")
    elif what == "dp":
        depth = scene.get("domain", {}).get("depth", 0.2)
        scene.setdefault("resolution", {})["dp"] = rng.choice(
            [depth / 4, depth / 4 + 1e-4, depth / 5, depth / 3.5, 0.03, 0.015, 1e-7])
    elif what == "gauge":
        length = scene.get("domain", {}).get("length", 1.0)
        scene["gauges"] = {"x": rng.choice([[0.0], [length], [length - 1e-9], [1e-9],
                                            [length * 0.5, length * 2], []])}
    elif what == "plate" and "column" not in scene and "bed" not in scene:
        dp = scene.get("resolution", {}).get("dp", 0.05)
        scene["plate"] = {"position": rng.choice(["A", "B", "C", "D", 0.1, 0.0, 0.35, "E"]),
                          "start": rng.choice([0.0, 0.3, 0.9]),
                          "length": rng.choice([dp / 3, dp, 0.5, 5.0]),
                          "thickness": rng.choice([dp / 10, 0.02, 0.2])}
    return scene, overrides


def _section_default(section: str):
    cls = next(f.metadata["section"] for f in fields(Scene) if f.name == section)
    return cls()


rng = random.Random(SEED)
CASES = []
for _k in range(N_CASES):
    base = rng.choice(sorted(BASES))
    CASES.append((base, *mutate(rng, BASES[base])))


@pytest.mark.parametrize("k", range(N_CASES))
def test_every_scene_is_refused_clearly_or_runs(k, tmp_path, capsys):
    base, scene, overrides = CASES[k]
    path = tmp_path / "scene.toml"
    try:
        path.write_text(tomli_w.dumps(scene))
    except (TypeError, ValueError):  # NaN and the like: written by hand, as a user would
        path.write_text(_by_hand(scene))
    out = tmp_path / "out"
    try:
        status = main(["run", str(path), *overrides, "--max-steps", "3", "-q", "-o", str(out)])
    except Exception as exc:  # in-process, a traceback is an exception that escaped main
        pytest.fail(f"CASES[{k}] raised {type(exc).__name__}: {exc}")
    err = capsys.readouterr().err.strip().splitlines()
    if status == 2:
        assert len([line for line in err if line.startswith("sphwave: error:")]) == 1, err
        line = err[-1]
        assert line.startswith("sphwave: error:"), err
        # the line names the offending key itself (a section.key, or the unknown key's name)
        keys = [f"{s}.{key}" for s, ks in schema().items() for key in ks]
        assert any(key in line for key in keys) or re.search(r"unknown key '\w+\.\w+'", line), \
            (k, line)
        return
    assert status in (0, 3), (status, err)
    with h5py.File(out / "timeseries.h5", "r") as f:  # a watchdog stop at t = 0 leaves
        assert status == 3 or "diagnostics/time" in f  # a file with no rows yet
    if (out / "particles.pvd").exists():
        assert read_pvd(out / "particles.pvd")


def _by_hand(scene: dict) -> str:
    lines = []
    for section, table in scene.items():
        if not isinstance(table, dict):
            lines.insert(0, f"{section} = {_toml(table)}")
            continue
        lines.append(f"[{section}]")
        lines.extend(f"{key} = {_toml(value)}" for key, value in table.items())
    return "\n".join(lines) + "\n"


def _toml(value) -> str:
    if isinstance(value, float) and value != value:
        return "nan"
    if isinstance(value, float) and value in (float("inf"), float("-inf")):
        return "inf" if value > 0 else "-inf"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {_toml(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return tomli_w.dumps({"v": value}).split("=", 1)[1].strip()
