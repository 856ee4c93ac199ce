"""The documentation matches the code: docs/scenes.md is the schema's, key by key."""

import re
import tomllib
from dataclasses import MISSING, fields
from pathlib import Path

import pytest

from sphwave.scene import Scene, SceneError, scene_from_dict
from sphwave.scenedoc import scenes_markdown

ROOT = Path(__file__).resolve().parent.parent
SCENES_MD = ROOT / "docs" / "scenes.md"


def test_scenes_md_is_up_to_date():
    assert SCENES_MD.read_text(encoding="utf-8") == scenes_markdown(), (
        "docs/scenes.md is out of date: run `sphwave scenes --markdown -o docs/scenes.md`")


def documented() -> dict[str, dict[str, str]]:
    """{section: {key: default as written}} read back from docs/scenes.md's tables."""
    out: dict[str, dict[str, str]] = {}
    section = ""
    for line in SCENES_MD.read_text(encoding="utf-8").splitlines():
        if m := re.match(r"## \[(\w+)\]", line):
            section = m.group(1)
        elif line.startswith("## Top level"):
            section = ""
        elif m := re.match(r"\| `(\w+)` \| [^|]+ \| `([^`]*)` \|", line):
            out.setdefault(section, {})[m.group(1)] = m.group(2)
    return out


def lists(value):
    """Tuples (nested too) as the lists TOML reads."""
    return [lists(v) for v in value] if isinstance(value, tuple) else value


def test_scenes_md_lists_every_key_with_the_schemas_default():
    """Every key the schema accepts is in the file, and its default, read back as TOML,
    is the schema's (a required key is marked so)."""
    docs = documented()
    assert set(docs) == {""} | {f.name for f in fields(Scene) if "section" in f.metadata}
    assert set(docs[""]) == {f.name for f in fields(Scene) if "section" not in f.metadata}
    for f in fields(Scene):
        cls = f.metadata.get("section")
        if cls is None:
            assert tomllib.loads(f"v = {docs[''][f.name]}")["v"] == f.default
            continue
        assert set(docs[f.name]) == {g.name for g in fields(cls)}, f.name
        for g in fields(cls):
            written = docs[f.name][g.name]
            default = g.default if g.default is not MISSING else g.default_factory()
            if written == "(required)":
                assert default == ()
                continue
            value = tomllib.loads(f"v = {written}")["v"]
            assert value == lists(default), f"{f.name}.{g.name}: docs {written}, schema {default!r}"


def test_scenes_md_lists_the_choices_the_parser_accepts():
    """For every key that takes one of a set of words, the words docs/scenes.md lists are
    those the error for a bad value names."""
    rows = {}
    section = ""
    for line in SCENES_MD.read_text(encoding="utf-8").splitlines():
        if m := re.match(r"## \[(\w+)\]", line):
            section = m.group(1)
        elif m := re.match(r"\| `(\w+)` \| string \| [^|]+ \| [^|]+ \| ([^|]+) \|", line):
            rows[(section, m.group(1))] = re.findall(r'"([^"]*)"', m.group(2))
    choices = {k: v for k, v in rows.items() if v}
    assert ("physics", "kernel") in choices and ("wavemaker", "theory") in choices
    for (section, key), listed in choices.items():
        with pytest.raises(SceneError) as err:
            scene_from_dict({section: {key: "?"}})
        named = re.findall(r"'([^']*)'", str(err.value).split("must be one of")[1])
        assert sorted(named) == sorted(listed), f"{section}.{key}"
