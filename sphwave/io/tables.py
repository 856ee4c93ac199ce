"""Result tables: the same rows as CSV, JSON and a Markdown table (for the README)."""

from __future__ import annotations

import csv
import json
from pathlib import Path


def write_table(rows: list[dict], outroot: Path, stem: str, shown: list[str] | None = None,
                note: str = "") -> None:
    """outroot/stem.{csv,json} with every column; stem.md with the `shown` ones (all if
    None) and `note` below the table."""
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with open(outroot / f"{stem}.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, keys)
        w.writeheader()
        w.writerows(rows)
    (outroot / f"{stem}.json").write_text(json.dumps(rows, indent=2))
    shown = shown or keys
    lines = ["| " + " | ".join(shown) + " |", "|" + "---|" * len(shown)]
    lines += ["| " + " | ".join(_fmt(r.get(k, "")) for k in shown) + " |" for r in rows]
    if note:
        lines += ["", note]
    (outroot / f"{stem}.md").write_text("\n".join(lines) + "\n")


def _fmt(v) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)
