"""docs/scenes.md, made from the scene schema (scene.py): every section and key with its
type, default, unit, allowed values and meaning. `sphwave scenes --markdown` prints it;
tests/test_docs.py fails when the committed file differs."""

from __future__ import annotations

import inspect
from dataclasses import MISSING, fields

from sphwave.scene import Scene

INTRO = """\
# Scene files

A scene is a TOML file (`cases/*.toml`); every key below can also be set on the command line
as `section.key=value` (`sphwave run cases/solitary_plate.toml resolution.dp=0.01`). Missing
keys take their defaults; the run writes the scene with every default filled in as
`scene.resolved.toml` beside its outputs. Sections marked *optional* are absent unless the
scene names them, and what they describe is then not built or computed.

*Generated from the schema in `sphwave/scene.py` by `sphwave scenes --markdown`; do not
edit by hand.*
"""


def _type_name(annotation: str) -> str:
    return {"float": "number", "int": "integer", "bool": "boolean", "str": "string",
            "str | float": "string or number", "tuple[float, ...]": "list of numbers",
            "tuple[tuple[float, float], ...]": "list of [x, z]"}.get(annotation, annotation)


def _default(value) -> str:
    if value == ():
        return "(required)"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, tuple):
        return str([list(v) if isinstance(v, tuple) else v for v in value]).replace("'", '"')
    return f"{value:g}" if isinstance(value, float) else str(value)


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def section_table(name: str, cls: type) -> list[str]:
    """A section's heading, its docstring and a row per key."""
    rows = [f"## [{name}]", "", inspect.cleandoc(cls.__doc__ or ""), "",
            "| key | type | default | unit | allowed | what it does |",
            "|---|---|---|---|---|---|"]
    for f in fields(cls):
        m = f.metadata
        default = f.default if f.default is not MISSING else f.default_factory()
        rows.append(f"| `{f.name}` | {_type_name(f.type)} | "
                    f"`{_default(default)}` | {m['unit'] or '-'} | {_cell(m['allowed'])} | "
                    f"{_cell(m['doc'])} |")
    return [*rows, ""]


def scenes_markdown() -> str:
    """The whole of docs/scenes.md."""
    out = [INTRO]
    top = [f for f in fields(Scene) if "section" not in f.metadata]
    out += ["## Top level", "", "| key | type | default | allowed | what it does |",
            "|---|---|---|---|---|"]
    out += [f"| `{f.name}` | {_type_name(f.type)} | `{_default(f.default)}` | "
            f"{f.metadata['allowed']} | {f.metadata['doc']} |" for f in top]
    out.append("")
    for f in fields(Scene):
        cls = f.metadata.get("section")
        if cls is None:
            continue
        lines = section_table(f.name, cls)
        if f.default is None:
            lines[0] += " (optional)"
        out += lines
    return "\n".join(out).rstrip() + "\n"
