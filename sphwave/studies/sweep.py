"""`sphwave sweep CASE.toml key=v1,v2,... [key2=...]`: a parameter sweep.

Every combination of the listed values (the Cartesian product, or with `zip_lists` the lists
taken in step) is one run of the case with those overrides, in its own folder named by its
values (`wavemaker.height=0.02,resolution.dp=0.01`). The table (sweep.csv, sweep.md,
sweep.json) has a row per run: its values, status, particles, steps, wall time, and the
metrics `sphwave validate` reports (crest height and time at each gauge, the celerity
between the first and last gauge and its error against sqrt(g (h + H))), and with a plate the
peak wave force and pressure on it, with pressure sensors each one's peaks and arrival
(analysis/impact.py). `sweep.png` plots one metric against the first swept key.
"""

from __future__ import annotations

import itertools
import math
import re
from pathlib import Path

from sphwave.io.folders import output_folder
from sphwave.io.tables import write_table
from sphwave.scene import Scene, SceneError, load_scene, parse_value
from sphwave.studies.executors import run_all
from sphwave.studies.runs import RunSpec


def parse_axes(texts: list[str]) -> dict[str, list[str]]:
    """{"wavemaker.height": ["0.01", "0.02"]} from ["wavemaker.height=0.01,0.02"]: values
    split at the commas outside brackets, so that a list value ([6.0,10.0]) stays whole."""
    axes: dict[str, list[str]] = {}
    for text in texts:
        key, sep, values = text.partition("=")
        if not sep or not key or not values:
            raise SceneError(f"sweep: {text!r}: expected key=v1,v2,...")
        if key in axes:
            raise SceneError(f"sweep: {key} is listed twice")
        axes[key] = _split(values)
    if not axes:
        raise SceneError("sweep: name at least one key=v1,v2,... to sweep")
    return axes


def _split(values: str) -> list[str]:
    parts, depth, current = [], 0, ""
    for ch in values:
        depth += {"[": 1, "]": -1}.get(ch, 0)
        if ch == "," and depth == 0:
            parts.append(current.strip())
            current = ""
        else:
            current += ch
    parts.append(current.strip())
    if any(not p for p in parts):
        raise SceneError(f"sweep: an empty value in {values!r}")
    return parts


def combinations(axes: dict[str, list[str]], zip_lists: bool = False) -> list[dict[str, str]]:
    """The runs' values: the Cartesian product of the lists, or with `zip_lists` the i-th
    value of every list together (the lists must then be equally long)."""
    keys = list(axes)
    if zip_lists:
        lengths = {k: len(v) for k, v in axes.items()}
        if len(set(lengths.values())) > 1:
            raise SceneError(f"sweep --zip: the lists must be equally long, not {lengths}")
        return [dict(zip(keys, vals, strict=True)) for vals in zip(*axes.values(), strict=True)]
    return [dict(zip(keys, vals, strict=True)) for vals in itertools.product(*axes.values())]


def folder_name(values: dict[str, str]) -> str:
    """A run's folder: its key=value pairs, with characters a path cannot hold replaced."""
    return ",".join(f"{k}={re.sub(r'[^A-Za-z0-9_.+-]', '_', v)}" for k, v in values.items())


def sweep_metrics(outdir: Path, scene: Scene) -> dict:
    """What `sphwave validate` reports for a run with gauges and a wave (crest, its time and
    the trailing wave's height at each gauge, the celerity against sqrt(g (h + H)) and
    against the same for the height measured), and with a plate its peak wave force and
    pressure."""
    from sphwave.analysis.validate import gauge_metrics

    row: dict = {}
    if scene.gauges is not None and scene.wavemaker is not None:
        m = gauge_metrics(outdir)
        big = scene.wavemaker.height
        for g in m["gauges"]:
            row[f"crest_over_H_x{g['x']:g}"] = g["crest_height_over_H"]
            row[f"crest_time_x{g['x']:g}"] = g["crest_time"]
            row[f"trailing_over_H_x{g['x']:g}"] = g["trailing_height"] / big
            if "crest_height_volume" in g:
                row[f"crest_volume_over_H_x{g['x']:g}"] = g["crest_height_volume"] / big
        row["celerity"] = m.get("celerity_first_to_last")
        row["celerity_error"] = m.get("celerity_first_to_last_error")
        # against sqrt(g (h + H')) for the height H' the gauges measured (their mean crest)
        measured = sum(g["crest_height"] for g in m["gauges"]) / len(m["gauges"])
        g0, h = scene.fluid.gravity, scene.domain.depth
        row["celerity_error_vs_measured_height"] = (
            m.get("celerity_first_to_last", math.nan) / math.sqrt(g0 * (h + measured)) - 1.0)
    if scene.plate is not None and scene.wavemaker is not None:
        from sphwave.analysis.plate import position_metrics

        p = position_metrics(outdir, scene)
        row["peak_force_N_per_m"] = p["max_wave_force_N_per_m"]
        row["peak_pressure_Pa"] = p["max_wave_pressure_Pa"]
    if scene.probes is not None:
        from sphwave.analysis.impact import sensor_metrics

        row |= sensor_metrics(outdir, scene)
    return row


def sweep_specs(case: str | Path, axes: dict[str, list[str]], outroot: Path,
                zip_lists: bool = False, fixed: list[str] = ()) -> list[RunSpec]:
    """One RunSpec per combination, every scene validated before anything runs (a bad value
    is refused with the key and the value named)."""
    specs = []
    for values in combinations(axes, zip_lists):
        overrides = [*fixed, *(f"{k}={v}" for k, v in values.items())]
        scene = load_scene(case, overrides)
        parsed = {k: parse_value(v) for k, v in values.items()}
        specs.append(RunSpec(scene, outroot / folder_name(values), parsed, sweep_metrics))
    return specs


def sweep(case: str | Path, axes: dict[str, list[str]], outroot: Path, zip_lists: bool = False,
          plot: str | None = None, progress: bool = True, workers: int | None = None,
          scheduler: str | None = None, threads: int | None = None) -> list[dict]:
    """Run the sweep (executors.run_all) and write sweep.{csv,md,json} and sweep.png."""
    specs = sweep_specs(case, axes, outroot, zip_lists)
    if plot is not None:  # refused before any run, not after all of them
        _check_plottable(plot, [s.scene for s in specs])
    output_folder(outroot)
    rows = run_all(specs, workers, scheduler, progress, threads)
    keys = list(axes)
    metrics = [k for k in dict.fromkeys(k for r in rows for k in r)
               if k not in keys and k not in ("status", "message", "particles", "steps",
                                               "t_end", "wall_s")]
    write_table(rows, outroot, "sweep",
                [*keys, "status", "particles", "steps", "wall_s", *metrics],
                f"Swept: {', '.join(keys)} ({'zipped' if zip_lists else 'every combination'}) "
                f"of {case}. Each run's folder: {outroot}/<key=value,...>; sweep.csv has every "
                "column, the watchdog's message of a stopped run included.")
    chosen = plot or next((m for m in metrics if m.startswith("crest_over_H")), None)
    if chosen is not None:
        if chosen not in metrics:
            raise SceneError(f"sweep --plot {chosen}: not a metric of this sweep; it has "
                             f"{', '.join(metrics)}")
        plot_sweep(rows, keys, chosen, outroot / "sweep.png")
    return rows


SENSOR_METRIC = re.compile(r"^(peak|peak_T|peak_mean|peak_mean_T|arrival_T)_[xz][-+.\de]+$")


def metric_names(scene: Scene) -> list[str]:
    """The columns `sweep_metrics` makes for `scene` (the sensors' are SENSOR_METRIC)."""
    names = []
    if scene.gauges is not None and scene.wavemaker is not None:
        for x in scene.gauges.x:
            names += [f"{k}_x{x:g}" for k in ("crest_over_H", "crest_time", "trailing_over_H",
                                              "crest_volume_over_H")]
        names += ["celerity", "celerity_error", "celerity_error_vs_measured_height"]
    if scene.plate is not None and scene.wavemaker is not None:
        names += ["peak_force_N_per_m", "peak_pressure_Pa"]
    return names


def _check_plottable(metric: str, scenes: list[Scene]) -> None:
    names = list(dict.fromkeys(n for s in scenes for n in metric_names(s)))
    sensors = any(s.probes is not None for s in scenes)
    if metric in names or (sensors and SENSOR_METRIC.match(metric)):
        return
    have = ", ".join(names) + (", the sensors' peak_*" if sensors else "") or "none"
    raise SceneError(f"sweep --plot {metric}: not a metric of this sweep; it has {have}")


def plot_sweep(rows: list[dict], keys: list[str], metric: str, path: Path) -> None:
    """`metric` against the first swept key, one line per combination of the others."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    first, others = keys[0], keys[1:]
    groups: dict[tuple, list[dict]] = {}
    for r in rows:  # by the values' text: a fixed override may be a list (gauges.x=[1, 2])
        groups.setdefault(tuple(str(r[k]) for k in others), []).append(r)
    numeric = all(isinstance(r[first], int | float) for r in rows)
    labels = list(dict.fromkeys(str(r[first]) for r in rows))
    for group, members in groups.items():
        xs = [r[first] if numeric else labels.index(str(r[first])) for r in members]
        ys = [r.get(metric) if isinstance(r.get(metric), int | float) else math.nan
              for r in members]
        label = ", ".join(f"{k}={v}" for k, v in zip(others, group, strict=True)) or None
        ax.plot(xs, ys, "o-", label=label)
    if not numeric:
        ax.set_xticks(range(len(labels)), labels)
    ax.set(xlabel=first, ylabel=metric, title=f"{metric} against {first}")
    if others:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
