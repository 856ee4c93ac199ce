"""`sphwave report OUTROOT [--only PART ...] [--analyse-only]`: the validation report.

Each part is a set of runs (studies/runs.py: reused when their folder holds the result of the
same resolved scene, resumed from a checkpoint after a stop) and a section of the report made
from their rows. The report is written to OUTROOT/validation.md (and, with `--docs`, to
docs/validation.md), headed by the commit, the date and the machine. Every run's commit is
read from its own scene.resolved.toml: a part whose runs come from another commit than the
report's is flagged as such, so one commit names all the numbers or the report says which do
not. A part not run yet says so, with the command that runs it and its expected cost.
"""

from __future__ import annotations

import math
import os
import platform
import time
from collections import Counter, defaultdict
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

from sphwave.io.folders import output_folder
from sphwave.provenance import git_commit
from sphwave.scene import Scene, SceneError, load_scene
from sphwave.studies import impact_ensemble, trains
from sphwave.studies.executors import run_all
from sphwave.studies.runs import RunSpec, finished_row


@dataclass(frozen=True)
class Part:
    """One section of the report: its runs, and a table made from their rows."""

    name: str
    title: str
    cost: str  # what it takes on 2 cores
    specs: Callable[[Path], list[RunSpec]]
    table: Callable[[list[dict]], list[str]]
    note: str = ""
    # (finished specs, their rows, OUTROOT/figures) -> [(png, caption)], drawn from the runs
    figures: Callable[[list[RunSpec], list[dict], Path], list[tuple[Path, str]]] | None = None


def _flume(outroot: Path) -> list[RunSpec]:
    from sphwave.studies.sweep import sweep_metrics

    base = load_scene("cases/solitary_flume_short.toml")
    ppds = (10, 20)
    return [RunSpec(_at(base, base.domain.depth / n), outroot / "flume" / f"ppd{n}", {"ppd": n},
                    sweep_metrics) for n in ppds]


def _at(scene: Scene, dp: float) -> Scene:
    return replace(scene, resolution=replace(scene.resolution, dp=dp))


def _flume_table(rows: list[dict]) -> list[str]:
    head = ["ppd", "particles", "steps", "wall time", "crest at x = 6 / 10 / 14 m",
            "by volume", "trailing wave at 14 m", "celerity 6 -> 14 m vs sqrt(g(h+H))"]
    body = [[r["ppd"], f"{r['particles']:,}", f"{r['steps']:,}", _wall(r),
             _crests(r, "crest_over_H_x", (6, 10, 14)),
             _crests(r, "crest_volume_over_H_x", (6, 10, 14)),
             f"{r.get('trailing_over_H_x14', math.nan):.3f} H",
             f"{100 * r.get('celerity_error', math.nan):+.2f} %"] for r in rows]
    return _markdown(head, body)


def _crests(row: dict, key: str, xs, digits: int = 3) -> str:
    return " / ".join(f"{row.get(f'{key}{x:g}', math.nan):.{digits}f}" for x in xs) + " H"


LADDER_PPD = (10, 20, 40)
LADDER_GAUGES = (2.0, 4.0, 6.0)


def _ladder(outroot: Path) -> list[RunSpec]:
    """The seed's wave (H/h = 0.12) in cases/solitary_flume_short.toml trimmed to 8 m, gauges
    at 2, 4, 6 m, to 6.7 s (before the end wall's reflection is back at 6 m)."""
    from sphwave.studies.accuracy import _rung

    base = load_scene("cases/solitary_flume_short.toml", [
        "domain.length=8.0", f"gauges.x=[{','.join(str(x) for x in LADDER_GAUGES)}]",
        "time.end=6.7", "output.vtu=false"])
    return [_rung(base, n, outroot / "ladder")._replace(metrics=_ladder_metrics)
            for n in LADDER_PPD]


def _ladder_metrics(outdir: Path, scene: Scene) -> dict:
    from sphwave.studies.accuracy import rung_metrics
    from sphwave.studies.sweep import sweep_metrics

    return {**rung_metrics(outdir, scene), **sweep_metrics(outdir, scene)}  # signed celerity


def _ladder_table(rows: list[dict]) -> list[str]:
    from sphwave.studies.accuracy import richardson_order

    xs = [f"{x:g}" for x in LADDER_GAUGES]
    head = ["ppd", "particles", "steps", "wall time", "crest at x = 2 / 4 / 6 m", "by volume",
            "celerity 2 -> 6 m vs sqrt(g(h+H))", "shape error (sech^2) at 2 / 4 / 6 m"]
    body = [[r["ppd"], f"{r['particles']:,}", f"{r['steps']:,}", _wall(r),
             _crests(r, "crest_over_H_x", LADDER_GAUGES, 4),
             _crests(r, "crest_volume_over_H_x", LADDER_GAUGES, 4),
             f"{100 * r.get('celerity_error', math.nan):+.2f} %",
             " / ".join(f"{100 * r.get(f'shape_error_x{x}', math.nan):.2f}" for x in xs)
             + " %"] for r in rows]
    out = _markdown(head, body)
    if len(rows) == 3:  # self-convergence of the crest from the three rungs' values
        for key, label in (("crest_over_H_x", "kernel sum"), ("crest_volume_over_H_x",
                                                               "volume")):
            cells = []
            for x in xs:
                v = [r.get(f"{key}{x}", math.nan) for r in rows]
                p = richardson_order(v, [r["ppd"] for r in rows])
                if math.isfinite(p) and p > 0:  # a limit only while converging
                    limit = v[2] + (v[2] - v[1]) / (2.0**p - 1.0)
                    cells.append(f"x = {x} m: order {p:.2f}, limit {limit:.4f} H")
                elif math.isfinite(p):
                    cells.append(f"x = {x} m: order {p:.2f}, the differences do not shrink")
                else:
                    cells.append(f"x = {x} m: the differences change sign or vanish")
            out += ["", f"Crest self-convergence by the {label} (Richardson, from the three "
                    "rungs): " + "; ".join(cells) + "."]
    return out


WAVE_THEORIES = ("boussinesq", "rayleigh", "kdv", "grimshaw")
WAVE_HEIGHTS = (0.04, 0.08)  # H/h = 0.2, 0.4 on h = 0.2 m
WAVE_GAUGES = (1.0, 3.0, 6.0)  # 5, 15 and 30 depths from the piston


def _waves(outroot: Path) -> list[RunSpec]:
    from sphwave.studies.sweep import sweep_metrics

    specs = []
    for ppd in (10, 20):
        for theory in WAVE_THEORIES:
            for big in WAVE_HEIGHTS:
                scene = load_scene("cases/solitary_theories.toml", [
                    f"wavemaker.theory={theory}", f"wavemaker.height={big}",
                    f"resolution.dp={0.2 / ppd:g}"])
                specs.append(RunSpec(scene, outroot / "waves" / f"{theory}_H{big:g}_ppd{ppd}",
                                     {"theory": theory, "H_over_h": big / 0.2, "ppd": ppd},
                                     sweep_metrics))
    return specs


def _waves_table(rows: list[dict]) -> list[str]:
    xs = [f"{x:g}" for x in WAVE_GAUGES]
    head = ["theory", "H/h", "ppd", "wall time", "crest at 5 / 15 / 30 h",
            "change 5 -> 30 h", "by volume", "trailing wave at 15 h",
            "celerity 5 -> 30 h vs sqrt(g(h+H'))"]
    body = []
    for r in rows:
        crests = [r.get(f"crest_over_H_x{x}", math.nan) for x in xs]
        body.append([r["theory"], f"{r['H_over_h']:.1f}", r["ppd"], _wall(r),
                     " / ".join(f"{c:.3f}" for c in crests) + " H",
                     f"{100 * (crests[-1] - crests[0]):+.1f} % of H",
                     _crests(r, "crest_volume_over_H_x", WAVE_GAUGES),
                     f"{100 * r.get(f'trailing_over_H_x{xs[1]}', math.nan):.2f} % of H",
                     f"{100 * r.get('celerity_error_vs_measured_height', math.nan):+.2f} %"])
    return _markdown(head, body)


def _still(outroot: Path) -> list[RunSpec]:
    from sphwave.scene import scene_from_dict

    points = [[x, z] for x in (1.0, 0.0) for z in (0.05, 0.1, 0.15)]
    specs = []
    for dp in (0.02, 0.01):
        scene = scene_from_dict({
            "name": "still_water", "domain": {"length": 1.0}, "resolution": {"dp": dp},
            "time": {"end": 5.0, "settle": 1.0}, "output": {"interval": 0.5, "vtu": False},
            "gauges": {"x": [0.005, 0.5, 0.995], "interval": 0.01},
            "probes": {"points": points, "size": dp, "interval": 0.01}})
        specs.append(RunSpec(scene, outroot / "still" / f"ppd{round(0.2 / dp)}",
                             {"ppd": round(0.2 / dp)}, _still_metrics))
    return specs


def _still_metrics(outdir: Path, scene: Scene) -> dict:
    """The largest fluid speed after 1 s (/ sqrt(g h)), the gauges' largest |eta| (/ dp) and
    the sensors' largest error against rho g (h - z), over the last half of the run."""
    import h5py
    import numpy as np

    h, g, dp = scene.domain.depth, scene.fluid.gravity, scene.resolution.dp
    with h5py.File(outdir / "timeseries.h5") as f:
        t, speed = f["diagnostics/time"][:], f["diagnostics/max_speed"][:]
        tg, eta = f["gauges/time"][:], f["gauges/eta"][:]
        tp, p, pts = f["probes/time"][:], f["probes/pressure"][:], f["probes/points"][:]
    late = tp >= 0.5 * scene.time.end
    hydro = scene.fluid.rho0 * g * (h - pts[:, 1])
    return {"max_speed_over_c": float(speed[t >= 1.0].max() / math.sqrt(g * h)),
            "max_eta_over_dp": float(np.abs(eta[tg >= 0.5 * scene.time.end]).max() / dp),
            "sensor_error": float(np.abs(p[late] / hydro - 1.0).max())}


def _still_table(rows: list[dict]) -> list[str]:
    head = ["ppd", "particles", "wall time", "largest speed after 1 s / sqrt(g h)",
            "gauges 5 mm from each wall and mid-tank, largest eta / dp",
            "wall sensors at 1/4, 1/2, 3/4 depth, largest error vs rho g (h - z)"]
    body = [[r["ppd"], f"{r['particles']:,}", _wall(r), f"{100 * r['max_speed_over_c']:.2f} %",
             f"{r['max_eta_over_dp']:.3f}", f"{100 * r['sensor_error']:.2f} %"] for r in rows]
    return _markdown(head, body)


# the case's own options (Molteni delta-SPH, DBC walls); Fourtakas' correction and the MLS
# filter with ghost-node walls changed the 20-ms peaks by less than the resolution did, at up
# to twice the cost (docs/notebook.md, 2026-12-17), so the report runs the defaults only
DAM_OPTIONS = {"molteni": []}
WINDOWS = (0.0, 0.001, 0.01, 0.02)


def _dam_break(outroot: Path) -> list[RunSpec]:
    specs = []
    for option, overrides in DAM_OPTIONS.items():
        for n in (50, 100, 200):
            scene = load_scene("cases/dam_break.toml", [*overrides, f"resolution.dp={0.292 / n}",
                                                        "time.end=0.6", "output.vtu=false"])
            specs.append(RunSpec(scene, outroot / "dam_break" / f"{option},H_dp={n}",
                                 {"options": option, "H_over_dp": n}, _impact_metrics))
    return specs


def _impact_metrics(outdir: Path, scene: Scene) -> dict:
    """analysis.impact.sensor_metrics for each of WINDOWS, keys prefixed w<window>_."""
    from sphwave.analysis.impact import sensor_metrics

    return {f"w{w:g}_{k}": v for w in WINDOWS for k, v in sensor_metrics(outdir, scene, w).items()}


def _dam_table(rows: list[dict]) -> list[str]:
    head = ["options", "H/dp", "wall time", *(f"{z} H: {w}" for z in ("0.1", "0.3")
                                            for w in ("raw", "1 ms", "10 ms", "20 ms"))]
    body = []
    for r in rows:
        cells = []
        for z in ("z0.0292", "z0.0876"):
            for w in WINDOWS:
                key = f"w{w:g}_peak_mean_{z}" if w > 0 else f"w0_peak_{z}"
                cells.append(f"{r.get(key, math.nan):.2f}")
        body.append([r["options"], r["H_over_dp"], _wall(r), *cells])
    return _markdown(head, body)


LOBOVSKY_RUNGS = (30, 60, 120)  # H / dp; dp = 10, 5, 2.5 mm (dp must divide 1.61 m)


def _lobovsky(outroot: Path) -> list[RunSpec]:
    return [RunSpec(load_scene("cases/dam_break_lobovsky.toml", [f"resolution.dp={0.3 / n}"]),
                    outroot / "lobovsky" / f"H_dp={n}", {"H_over_dp": n},
                    impact_ensemble.metrics)
            for n in LOBOVSKY_RUNGS]


def _lobovsky_table(rows: list[dict]) -> list[str]:
    from sphwave.analysis.impact import lobovsky_peaks
    from sphwave.studies.accuracy import richardson_order

    exp = lobovsky_peaks()  # the case's sensors sit at its heights (tests/test_report.py)
    sensors = sorted(exp)
    head = ["H/dp", "wall time", "arrival at 3 mm (T)",
            *(f"{1000 * z:g} mm: peak (T)" for z in sensors),
            "3 mm: peak / experiment's median - 1"]
    body = []
    for r in rows:
        cells = [f"{r.get(f'peak_z{z:g}', math.nan):.2f} ({r.get(f'peak_T_z{z:g}', math.nan):.2f})"
                 for z in sensors]
        err = r.get("peak_z0.003", math.nan) / exp[0.003][0] - 1.0
        body.append([r["H_over_dp"], _wall(r), f"{r.get('arrival_T_z0.003', math.nan):.2f}",
                     *cells, _percent(err) + " %"])
    body.append(["experiment (median; 2.5-97.5 %)", "", "",
                 *(f"{exp[z][0]:.2f} ({exp[z][1]:.2f}-{exp[z][2]:.2f})"
                   for z in sensors), ""])
    if len(rows) == 3:
        orders = [richardson_order([r.get(f"{key}z{z:g}", math.nan) for r in rows],
                                   [r["H_over_dp"] for r in rows])
                  for key, z in (("arrival_T_", 0.003), *(("peak_", z) for z in sensors))]
        body.append(["observed order", "", f"{orders[0]:.2f}", *(f"{o:.2f}" for o in orders[1:]),
                     ""])
    return _markdown(head, body)


def _plate(outroot: Path) -> list[RunSpec]:
    from sphwave.studies.plate_positions import position_specs

    base = load_scene("cases/solitary_plate.toml", ["resolution.dp=0.01", "domain.length=16.0",
                                                    "time.end=14.0", "output.interval=0.5"])
    return position_specs(base, outroot / "plate")


def _plate_table(rows: list[dict]) -> list[str]:
    from sphwave.analysis.plate import read_seed_table

    seed = read_seed_table()
    head = ["position", "wall time", "max H/h at gauge I / II / III (ours)", "seed's Table 2",
            "ours / seed's - 1 at I / II / III",
            "p* (ours)", "F* (ours)", "seed's Table 5 p*, F*"]
    body = []
    for r in rows:
        s = seed.get(r["position"], {})
        ours = " / ".join(f"{r.get(f'max_H_over_h_gauge_{g}', math.nan):.4f}"
                          for g in PLATE_GAUGES)
        theirs = " / ".join(f"{s.get(f'max_H_over_h_gauge_{g}', math.nan):.4f}"
                            for g in PLATE_GAUGES)
        diff = " / ".join(_percent(_rel(r, s, f"max_H_over_h_gauge_{g}"))
                          for g in PLATE_GAUGES)
        body.append([r["position"], _wall(r), ours, theirs, diff + " %",
                     f"{r.get('max_nondim_pressure', math.nan):.2f}",
                     f"{r.get('max_nondim_force', math.nan):.2f}",
                     f"{s.get('max_nondim_pressure', math.nan):.3g}, "
                     f"{s.get('max_nondim_force', math.nan):.3g}"])
    return _markdown(head, body) + ["", "Where we agree and differ:", *_plate_agreement(rows, seed)]


PLATE_GAUGES = ("I", "II", "III")


def _rel(row: dict, seed: dict, key: str) -> float:
    """ours / seed - 1 (nan where either is missing)."""
    return row.get(key, math.nan) / seed.get(key, math.nan) - 1.0


def _percent(fraction: float) -> str:
    """A signed whole percentage ("+0", never "-0")."""
    return f"{round(100 * fraction):+d}" if math.isfinite(fraction) else "nan"


def _pct(fraction: float) -> str:
    """A signed percentage to a tenth ("nan %" for a missing value)."""
    return f"{100 * fraction:+.1f} %"


def _trend(values: list[float]) -> str:
    """How a sequence runs from its first to its last value."""
    steps = [b - a for a, b in zip(values[:-1], values[1:], strict=True)]
    if all(d > 0 for d in steps):
        return "rises"
    if all(d < 0 for d in steps):
        return "falls"
    return "is not monotone"


def _plate_agreement(rows: list[dict], seed: dict) -> list[str]:
    """Bullets comparing the rows (positions in order) with the seed's Tables 2 and 5."""
    by = {r["position"]: r for r in rows}
    have = [p for p in "ABCD" if p in by and p in seed]

    def series(table: dict, key: str, positions: list[str]) -> list[float]:
        return [table[p].get(key, math.nan) for p in positions]

    def listed(values: list[float], digits: int = 4) -> str:
        return ", ".join(f"{v:.{digits}f}" for v in values)

    out = []
    key = "max_H_over_h_gauge_I"
    upstream = [p for p in have if p != "D"]
    if upstream:
        worst = max(abs(_rel(by[p], seed[p], key)) for p in upstream)
        line = (f"- Gauge I (2 m before the plate, the incident wave): ours "
                f"{listed(series(by, key, have))} at {', '.join(have)}; the seed's agree "
                f"within {100 * worst:.0f} % at {', '.join(upstream)}")
        at_d = _rel(by["D"], seed["D"], key) if "D" in have else math.nan
        if at_d > 0.1:  # the seed's D far below the wave that reaches gauge I first
            line += (f", and its {seed['D'][key]:.4f} at D (ours {_percent(at_d)} %) cannot be "
                     "the incident wave, whose crest passes gauge I before anything the plate "
                     "reflects gets back to it")
        out.append(line + ".")
    key, submerged = "max_H_over_h_gauge_II", [p for p in "ABC" if p in have]
    if len(submerged) >= 2:
        ours, theirs = series(by, key, submerged), series(seed, key, submerged)
        out.append(f"- Gauge II (over the plate), {'-'.join(submerged)}: ours {_trend(ours)} "
                   f"({listed(ours)}), the seed's {_trend(theirs)} ({listed(theirs)}). A wave "
                   "running onto the shallower water over the plate shoals: Green's law "
                   "(d/d')^(1/4) gives 1.19 H over a long plate at B and 1.41 H at C. At D "
                   "the plate is in the surface and the gauge reads water thrown over it, "
                   "not a wave height.")
    key = "max_H_over_h_gauge_III"
    if have:
        cells = [f"{p} {by[p][key]:.4f} against {seed[p][key]:.4f} "
                 f"({_percent(_rel(by[p], seed[p], key))} %)" for p in have]
        out.append(f"- Gauge III (2 m past the plate): {'; '.join(cells)}; ours "
                   f"{_trend(series(by, key, have))} from {have[0]} to {have[-1]}, the seed's "
                   f"{_trend(series(seed, key, have))}.")
    if len(have) >= 2:
        trends = [f"{name}: ours {_trend(series(by, k, have))}, the seed's "
                  f"{_trend(series(seed, k, have))}"
                  for name, k in (("p*", "max_nondim_pressure"), ("F*", "max_nondim_force"))]
        out.append(f"- Pressure and force from {have[0]} to {have[-1]}: {'; '.join(trends)}. "
                   "At D both of ours are the water thrown onto the plate.")
    return out


def _speed(outroot: Path) -> list[RunSpec]:
    base = load_scene("cases/dualsphysics_plate.toml")
    ours = load_scene("cases/dualsphysics_plate.toml", [
        "resolution.coefh=2.0", "physics.kernel=wendland", "physics.density_filter=mls",
        "physics.xsph=0.5", "physics.density_diffusion=none", "physics.boundary=mdbc"])
    return [RunSpec(base, outroot / "speed" / "dualsphysics_settings",
                    {"settings": "DualSPHysics' (cubic h = 1.3 dp, DBC, Molteni 0.1)"}),
            RunSpec(ours, outroot / "speed" / "sphwave_defaults",
                    {"settings": "ours (Wendland h = 2 dp, MLS, XSPH 0.5, ghost-node walls)"})]


def _speed_table(rows: list[dict]) -> list[str]:
    head = ["settings", "particles", "steps", "wall time for 0.5 s", "M particle-steps/s",
            "DualSPHysics 5.4 CPU, its settings (project anchor, 2026-12-16)"]
    body = [[r["settings"], f"{r['particles']:,}", f"{r['steps']:,}", _wall(r),
             f"{r['particles'] * r['steps'] / r['wall_s'] / 1e6:.2f}", "53.5 s"] for r in rows]
    return _markdown(head, body)


HARD = {  # the hard cases as tests/test_hard_cases.py runs them by default (its short versions)
    "dam break, a/25 to T = 9.8": ("dam_break.toml", []),
    "steep wave H/h = 0.5 breaking over a plate at C, 4 m flume, 10 ppd, 3.5 s": (
        "steep_solitary_plate.toml", ["domain.length=4.0", "plate.start=1.5",
                                      "gauges.x=[1.0,2.0]", "time.end=3.5",
                                      "resolution.dp=0.02"]),
    "impulsive piston at 0.2 m/s, 10 ppd, 1.5 s": ("impulsive_piston.toml",
                                                   ["time.end=1.5", "resolution.dp=0.02"]),
    "the seed's wave over the plate at D (in the surface), 10 ppd, 13 s": (
        "solitary_plate.toml", ["plate.position=D"]),
}


def _hard(outroot: Path) -> list[RunSpec]:
    specs = []
    for i, (label, (case, overrides)) in enumerate(HARD.items()):
        scene = load_scene(f"cases/{case}", [*overrides, "output.vtu=false"])
        specs.append(RunSpec(scene, outroot / "hard" / f"{i}_{Path(case).stem}",
                             {"case": label}, _stability_metrics))
    return specs


def _stability_metrics(outdir: Path, scene: Scene) -> dict:
    """From /diagnostics: the density range, the fluid's mass change, the deepest fluid
    centre behind a solid's surface (dp), and the largest gain of the total energy over its
    start (the scheme conserves kinetic + potential + elastic energy; only a piston adds)."""
    import h5py
    import numpy as np

    with h5py.File(outdir / "timeseries.h5") as f:
        d = {k: f[f"diagnostics/{k}"][:] for k in (
            "rho_min", "rho_max", "mass", "max_penetration", "kinetic_energy",
            "potential_energy", "elastic_energy", "wall_elastic_energy")}
    energy = (d["kinetic_energy"] + d["potential_energy"] + d["elastic_energy"]
              + d["wall_elastic_energy"])
    return {"rho_min": float(d["rho_min"].min()), "rho_max": float(d["rho_max"].max()),
            "mass_change": float(np.abs(d["mass"] - d["mass"][0]).max() / d["mass"][0]),
            "max_penetration_dp": float(np.nanmax(d["max_penetration"]) / scene.resolution.dp),
            "energy_gain": float(energy.max() / energy[0] - 1.0)}


def _hard_table(rows: list[dict]) -> list[str]:
    head = ["case", "status", "particles", "steps", "wall time", "density (kg/m^3)",
            "mass change", "deepest fluid centre behind a surface",
            "largest total energy over its start"]
    body = [[r["case"], r["status"], f"{r['particles']:,}", f"{r['steps']:,}", _wall(r),
             f"{r['rho_min']:.1f}-{r['rho_max']:.1f}", f"{r['mass_change']:.1e}",
             f"{r['max_penetration_dp']:.3f} dp", f"{100 * r['energy_gain']:+.2f} %"]
            for r in rows]
    return _markdown(head, body)


RUNUP_PPD = (10, 20, 40)
RUNUP_HEIGHTS = (0.024, 0.04)  # H/h = 0.12 and 0.2 on h = 0.2 m


def _runup(outroot: Path) -> list[RunSpec]:
    """cases/solitary_wall.toml at H/h = 0.12 and 0.2, 10, 20 and 40 ppd, the cheap rungs
    first (a stopped report has them)."""
    return [_wave_rung("cases/solitary_wall.toml", big, ppd, outroot / "runup",
                       {"H_over_h": big / 0.2, "ppd": ppd}, _runup_metrics)
            for ppd in RUNUP_PPD for big in RUNUP_HEIGHTS]


def _wave_rung(case: str, big: float, ppd: int, folder: Path, values: dict,
               metrics: Callable[[Path, Scene], dict], extra: tuple[str, ...] = ()) -> RunSpec:
    """A solitary wave of height `big` in `case` (depth 0.2 m) at `ppd` particles per
    depth, without VTU files, in folder/H<big>_ppd<ppd>."""
    scene = load_scene(case, [f"wavemaker.height={big}", f"resolution.dp={0.2 / ppd:g}",
                              "output.vtu=false", *extra])
    return RunSpec(scene, folder / f"H{big:g}_ppd{ppd}", values, metrics)


def _runup_metrics(outdir: Path, scene: Scene) -> dict:
    from sphwave.analysis.runup import face_maxima, gauge_maximum, incident_crest
    from sphwave.theory.solitary import su_mirie_runup

    h, big = scene.domain.depth, scene.wavemaker.height
    wall = face_maxima(outdir).get("end wall", (math.nan, math.nan, math.nan))
    kernel, volume = incident_crest(outdir, 0.5 * scene.domain.length)
    return {"runup_over_h": wall[0] / h, "runup_time": wall[1],
            "gauge_at_wall_over_h": gauge_maximum(outdir, scene.domain.length) / h,
            "incident_over_H": kernel / big, "incident_volume_over_H": volume / big,
            "theory_over_h": su_mirie_runup(big, h) / h,
            "theory_measured_over_h": su_mirie_runup(kernel, h) / h}


def _runup_table(rows: list[dict]) -> list[str]:
    head = ["H/h", "ppd", "particles", "wall time", "incident crest (kernel / volume)",
            "R/h at the wall (runup probe)", "gauge 1 mm from the wall", "Su & Mirie R/h",
            "probe vs theory", "probe vs theory at the measured crest", "gauge vs theory"]
    body = [[f"{r['H_over_h']:.2f}", r["ppd"], f"{r['particles']:,}", _wall(r),
             f"{r.get('incident_over_H', math.nan):.3f} / "
             f"{r.get('incident_volume_over_H', math.nan):.3f} H",
             f"{r.get('runup_over_h', math.nan):.4f}",
             f"{r.get('gauge_at_wall_over_h', math.nan):.4f}",
             f"{r.get('theory_over_h', math.nan):.4f}",
             _pct(r.get("runup_over_h", math.nan) / r.get("theory_over_h", math.nan) - 1),
             _pct(r.get("runup_over_h", math.nan)
                      / r.get("theory_measured_over_h", math.nan) - 1),
             _pct(r.get("gauge_at_wall_over_h", math.nan)
                  / r.get("theory_over_h", math.nan) - 1)] for r in rows]
    return _markdown(head, body) + _order_lines(rows, "H_over_h", "H/h", "R/h", (
        ("runup_over_h", "the probe"), ("gauge_at_wall_over_h", "the gauge")))


def _order_lines(rows: list[dict], group: str, group_label: str, what: str,
                 readings: tuple[tuple[str, str], ...]) -> list[str]:
    """For each wave (rows[group]) run at three resolutions, a line per reading (key,
    label): its values at the three rungs, the observed order and Richardson's limit at the
    rungs' refinement ratio."""
    from sphwave.studies.accuracy import richardson_order

    out = []
    for e in sorted({round(r[group], 9) for r in rows}):  # one line per wave, not per float
        rungs = sorted((r for r in rows if abs(r[group] - e) < 1e-9), key=lambda r: r["ppd"])
        if len(rungs) != 3:
            continue
        ppds = " / ".join(str(r["ppd"]) for r in rungs)
        ratio = rungs[1]["ppd"] / rungs[0]["ppd"]
        for key, label in readings:
            v = [r.get(key, math.nan) for r in rungs]
            p = richardson_order(v, [r["ppd"] for r in rungs])
            text = ("a rung has no reading" if not all(map(math.isfinite, v)) else
                    f"order {p:.2f}, limit {v[2] + (v[2] - v[1]) / (ratio**p - 1.0):.4f}"
                    if math.isfinite(p) and p > 0 else
                    f"order {p:.2f}, the differences do not shrink" if math.isfinite(p)
                    else "the differences change sign or vanish")
            out += ["", f"{group_label} = {e:.2f}, {label}: {what} "
                    f"{' / '.join(f'{x:.4f}' for x in v)} at {ppds} ppd; {text}."]
    return out


def _beach(outroot: Path) -> list[RunSpec]:
    """cases/solitary_beach.toml with the walls near the surface from their ghosts
    (physics.wall_surface = "ghost"): the breaking wave H/d = 0.2 at 10, 20 and 40 ppd (2, 4
    and 8 spacings tall), and the non-breaking H/d = 0.04 at 40 ppd (1.6 spacings tall)."""
    return [_wave_rung("cases/solitary_beach.toml", big, ppd, outroot / "beach",
                       {"H_over_d": big / 0.2, "ppd": ppd}, _beach_metrics,
                       ("physics.wall_surface=ghost",))
            for big, ppd in ((0.04, 10), (0.04, 20), (0.04, 40), (0.008, 40))]


def _beach_metrics(outdir: Path, scene: Scene) -> dict:
    from sphwave.analysis.runup import face_maxima
    from sphwave.theory.solitary import synolakis_breaking_runup, synolakis_runup

    d, big = scene.domain.depth, scene.wavemaker.height
    none = (math.nan, math.nan, math.nan)
    bed = face_maxima(outdir).get("sloping bed", none)
    edge = face_maxima(outdir, "contact").get("sloping bed", none)
    law = (synolakis_runup(big, d, 19.85) if big / d < 0.044
           else synolakis_breaking_runup(big, d))
    return {"runup_over_d": bed[0] / d, "runup_time": bed[1], "shoreline_x": bed[2],
            "contact_over_d": edge[0] / d, "contact_time": edge[1], "contact_x": edge[2],
            "law_over_d": law / d, "wave_in_spacings": big / scene.resolution.dp}


def _beach_table(rows: list[dict]) -> list[str]:
    head = ["H/d", "ppd", "wave height in spacings", "particles", "wall time",
            "R/d, water's top (probe)", "R/d, contact (probe)", "Synolakis R/d",
            "ours vs law (top / contact)", "highest edge at x (contact)"]
    body = [[f"{r['H_over_d']:.2f}", r["ppd"], f"{r.get('wave_in_spacings', math.nan):.1f}",
             f"{r['particles']:,}", _wall(r), f"{r.get('runup_over_d', math.nan):.3f}",
             f"{r.get('contact_over_d', math.nan):.3f}", f"{r.get('law_over_d', math.nan):.3f}",
             _pct(r.get("runup_over_d", math.nan) / r.get("law_over_d", math.nan) - 1) + " / "
             + _pct(r.get("contact_over_d", math.nan) / r.get("law_over_d", math.nan) - 1),
             f"{r.get('contact_x', math.nan):.3f} m"] for r in rows]
    return _markdown(head, body) + _order_lines(rows, "H_over_d", "H/d", "R/d", (
        ("runup_over_d", "the water's top"), ("contact_over_d", "the contact")))


def _flume_figures(specs: list[RunSpec], rows: list[dict], folder: Path) -> list:
    from sphwave.analysis.plots import plot_gauges_vs_theory
    from sphwave.analysis.validate import gauge_metrics

    spec, row = specs[-1], rows[-1]  # the finest rung
    path = plot_gauges_vs_theory(spec.outdir, gauge_metrics(spec.outdir),
                                 folder / f"flume_{row['ppd']}ppd_gauges.png")
    return [(path, f"gauges at {row['ppd']} particles per depth against theory")]


def _ladder_figures(specs: list[RunSpec], rows: list[dict], folder: Path) -> list:
    from sphwave.studies.accuracy import _plot

    errors = [f"{k}_x{x:g}" for k in ("crest_error", "shape_error") for x in LADDER_GAUGES]
    path = folder / "ladder.png"
    _plot([{k: r.get(k, math.nan) for k in ("ppd", "wall_s", "particles", *errors)}
           for r in rows], errors, [], path)
    return [(path, "crest and shape errors against wall time and particles")] \
        if path.exists() else []


def _waves_figures(specs: list[RunSpec], rows: list[dict], folder: Path) -> list:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), sharey=True)
    for ax, e in zip(axes, (0.2, 0.4), strict=True):
        for r in rows:
            if abs(r["H_over_h"] - e) < 1e-9:
                ys = [r.get(f"crest_over_H_x{x:g}", math.nan) for x in WAVE_GAUGES]
                ax.plot([x / 0.2 for x in WAVE_GAUGES], ys, "o-" if r["ppd"] == 20 else "o:",
                        color=f"C{WAVE_THEORIES.index(r['theory'])}",
                        label=f"{r['theory']}, {r['ppd']} ppd")
        ax.axhline(1.0, color="k", lw=0.5)
        ax.set(xlabel="distance from the piston (depths)", title=f"H/h = {e}")
    axes[0].set(ylabel="crest / H")
    axes[1].legend(fontsize=7)
    fig.tight_layout()
    path = folder / "waves.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return [(path, "crest against distance for each theory (dotted: 10 ppd)")]


def _runup_figures(specs: list[RunSpec], rows: list[dict], folder: Path) -> list:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    for i, e in enumerate(sorted({r["H_over_h"] for r in rows})):
        rungs = sorted((r for r in rows if abs(r["H_over_h"] - e) < 1e-9),
                       key=lambda r: r["ppd"])
        ppd = [r["ppd"] for r in rungs]
        theory = rungs[0]["theory_over_h"]
        for key, style, what in (("runup_over_h", "o-", "probe"),
                                 ("gauge_at_wall_over_h", "s:", "gauge 1 mm off")):
            ax.plot(ppd, [r.get(key, math.nan) / theory for r in rungs], style, color=f"C{i}",
                    label=f"H/h = {e:.2f}, {what}")
    ax.axhline(1.0, color="k", lw=0.5)
    ax.set(xscale="log", xticks=list(RUNUP_PPD), xticklabels=[str(n) for n in RUNUP_PPD],
           xlabel="particles per depth", ylabel="R / Su & Mirie's R",
           title="run-up at a vertical wall")
    ax.minorticks_off()
    ax.legend(fontsize=7)
    fig.tight_layout()
    path = folder / "runup_wall.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return [(path, "run-up at the wall over Su & Mirie's, against resolution")]


def _plate_figures(specs: list[RunSpec], rows: list[dict], folder: Path) -> list:
    import shutil

    from sphwave.analysis.plots import plot_plate_study

    paths = plot_plate_study(specs[0].outdir.parent, [s.outdir.name for s in specs])
    out = []
    for path in paths:
        shutil.copyfile(path, folder / f"plate_{path.name}")
        out.append((folder / f"plate_{path.name}", path.stem.replace("_", " ")))
    return out


PARTS = {p.name: p for p in (
    Part("flume", "The seed's solitary wave in the 18 m flume (H/h = 0.12, to 13 s)",
         "about 45 minutes", _flume, _flume_table,
         "Crests are eta = z_surface - h (kernel-sum surface, every 0.01 s) over H; the "
         "trailing wave is the largest |eta| after the crest has passed.", _flume_figures),
    Part("ladder", "What accuracy costs: the seed's wave at 10, 20 and 40 particles per depth "
         "(8 m flume, to 6.7 s)", "about 30 minutes", _ladder, _ladder_table,
         "Reference: theory for the celerity and the sech^2 shape (crest-aligned RMS over "
         "|t - t_crest| <= 2 / (k c), over H); the crest's own limit comes from the three "
         "rungs, which does not take the finest as exact.", _ladder_figures),
    Part("waves", "Wave generation: each wavemaker.theory at H/h = 0.2 and 0.4 (8 m flume)",
         "about 35 minutes", _waves, _waves_table,
         "Crests at 5, 15 and 30 depths from the piston over the H the paddle was given; the "
         "trailing wave is the largest |eta| at 15 depths later than two wave time scales "
         "after the crest; H' is the mean measured crest. Goal (issue 24): at 20 ppd a crest "
         "that changes by less than 1 % of H from 5 to 30 depths, a trailing wave below 2 %.",
         _waves_figures),
    Part("still", "Still water (1 m tank, settled 1 s, then 5 s)", "about 3 minutes",
         _still, _still_table),
    Part("dam_break", "Dam-break impact on the far wall (cases/dam_break.toml, to 0.6 s)",
         "about 12 minutes", _dam_break, _dam_table,
         "Peak p / (rho0 g H) of each sensor (H = 0.292 m, the column's height), raw (every "
         "step) and of running means over 1, 10 and 20 ms (analysis/impact.py)."),
    Part("lobovsky", "Dam-break impact on Lobovsky et al.'s (2014) sensors "
         "(cases/dam_break_lobovsky.toml, H = 0.3 m, to 0.6 s)", "about 20 minutes",
         _lobovsky, _lobovsky_table,
         "Peak p / (rho0 g H) of each 4.2-mm sensor, every step (no time averaging), and T = "
         "t sqrt(g / H); the arrival is the first reading above 0.05 rho0 g H. The experiment: "
         "Lobovsky et al.'s Table 2 (100 repetitions; sphwave/data/lobovsky_2014_peaks.csv). "
         "Observed order by Richardson over the three rungs (nan: the differences change "
         "sign)."),
    Part("lobovsky_ensemble", "Dam-break impact with the walls that let water climb: an "
         "ensemble over c0 (cases/dam_break_lobovsky.toml, H/dp = 30, 60, 90)",
         "about 40 minutes (Zen 5; a Zen 1 is about 4 times slower)",
         impact_ensemble.specs, impact_ensemble.table,
         "Members differ only in fluid.coefsound (19-21, the case's 20 within 5 %); the walls "
         "are " + ", ".join(f"`{o}`" for o in impact_ensemble.CLIMBING) + " (studies/"
         "impact_ensemble.py says why). Peaks are raw (every step, no time averaging) over "
         "rho0 g H, the 4.2-mm sensors of the case; the arrival is the first reading above "
         "0.05 rho0 g H. The observed order is Richardson's for unequal ratios (Roache 1998) "
         "on the rungs' medians.", impact_ensemble.figures),
    Part("plate", "The plate at A-D, 20 particles per depth, next to the seed's tables",
         "about 3 hours", _plate, _plate_table,
         "p* and F*: the wave pressure at gauge II and force, 0.1-s running means, over "
         "rho0 g H and rho0 g H L (analysis/plate.py); the seed does not state its own "
         "normalisation, so its Table 5 stands beside ours, not against it.", _plate_figures),
    Part("hard", "Hard cases: stability", "about 10 minutes", _hard, _hard_table,
         "Density range over every sample; the mass change is the largest relative change of "
         "the fluid's mass (particles are never created or removed); the depth behind a "
         "surface is 0 in front of every solid (the watchdog stops a run at 0.25 dp). With a "
         "moving piston the total energy grows by the piston's work; the energy budgets, "
         "with the still twin's drift, are the tests' (tests/test_hard_cases.py) and "
         "validation_history.md's."),
    Part("runup", "Run-up at a vertical wall: solitary waves H/h = 0.12 and 0.2 "
         "(cases/solitary_wall.toml, 6 m flume)", "about 35 minutes (Zen 5)", _runup,
         _runup_table,
         "R is the highest water touching the end wall over the still level (sphwave/runup.py: "
         "the top of the highest touching particle's cell), against Su & Mirie's (1980) "
         "R/h = 2e + e^2/2 + 3e^3/4 at e = H/h and at the measured incident crest (the mean "
         "of the gauges at 2 and 3 m, kernel sum); the gauge is the kernel-sum surface 1 mm "
         "from the wall. The walls near the surface are the fluid's mirror images "
         "(physics.wall_surface = \"mirror\", docs/method.md, Mirror walls), and Monaghan's "
         "force from the bed and the end wall acts only on fluid closer than 0.75 dp to a "
         "wall particle (physics.wall_repulsion = \"lennard_jones\", "
         "physics.repulsion_range = 0.75; docs/method.md, Wall repulsion).", _runup_figures),
    Part("beach", "Run-up on the 1:19.85 beach (cases/solitary_beach.toml)",
         "about 4 hours", _beach, _beach_table,
         "R is the highest water touching the slope (sphwave/runup.py) over the still level; "
         "the law is Synolakis' (1987) non-breaking R/d = 2.831 sqrt(cot beta) (H/d)^1.25 "
         "below H/d = 0.044 and his breaking-wave fit R/d = 1.109 (H/d)^0.582 above."),
    Part("trains", "Wave trains: regular, absorbed, focused and irregular (cases/regular_wave, "
         "regular_wall, focused_group, irregular_sea)", "about 5 hours (2 without the finer "
         "rung)", trains.specs, trains.table,
         "Mean H is the zero-crossing waves' over the paddle's periods 5-15 as they pass the "
         "gauge (5-25 against the wall), over the target H; Kr by Mansard & Funke from three "
         "gauges at the wave's frequency, and the paddle's own reflection |Z_I - Z_target| / "
         "|Z_R|; the growth is the last third's mean H over the first third's "
         "(analysis/wavetrain.py; `sphwave waves OUTDIR` prints the same).", trains.figures),
    Part("speed", "Speed: DualSPHysics' solitary wave over a plate, 0.5 s",
         "about 1 minute", _speed, _speed_table,
         "Wall time of the time loop, outputs included, with Numba's cache warm (a first run "
         "after an install also compiles). This machine's speed swings 1.5x within minutes, "
         "so a speed claim is a ratio against a fixed commit run interleaved with it in one "
         "sitting (validation_history.md, Speed). Here h = coefh dp. DualSPHysics reads "
         "its coefh as h = coefh sqrt(2) dp in 2D (JSpaceCtes::ComputeFinalH), so if the "
         "anchor's case named coefh = 1.3 its h was 1.84 dp and its support held about twice "
         "these neighbours; the anchor's XML is not in the repository, so this is not checked "
         "(docs/notebook.md, 2026-12-22, night)."),
)}


def _wall(row: dict) -> str:
    s = row.get("wall_s", math.nan)
    return f"{s:,.0f} s" if s >= 10 else f"{s:.1f} s"


def _markdown(head: list[str], body: list[list]) -> list[str]:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    return lines + ["| " + " | ".join(str(c) for c in row) + " |" for row in body]


def run_commit(outdir: Path) -> str:
    """The commit a run's scene.resolved.toml names ("" if none)."""
    try:
        for line in (outdir / "scene.resolved.toml").read_text().splitlines():
            if line.startswith("# git_commit:"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return ""


def machine() -> str:
    """Cores, CPU model and memory of this machine."""
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    return f"{os.cpu_count()} cores, {model}, {mem:.0f} GiB"


def section(part: Part, specs: list[RunSpec], rows: list[dict | None], commit: str,
            figures: Path | None = None) -> list[str]:
    """The part's heading, table, note and, once all its runs are done, its figures (drawn
    into `figures`); what is missing or from another commit said."""
    out = [f"## {part.title}", ""]
    done = [r for r in rows if r is not None]
    if not done:
        return out + [f"Not run on this commit: `sphwave report OUTROOT --only {part.name}` "
                      f"({part.cost} on 2 cores).", ""]
    # a run whose metrics failed has only the standard columns: its cells read nan
    filled = [defaultdict(lambda: math.nan, r) for r in done]
    out += part.table(filled)
    failed = [r for r in done if "metrics:" in str(r.get("message", ""))]
    out += [f"- metrics failed: {r.get('message', '')}" for r in failed]
    if part.note:
        out += ["", part.note]
    if part.figures is not None and figures is not None and len(done) == len(specs):
        figures.mkdir(parents=True, exist_ok=True)
        for path, caption in part.figures(specs, filled, figures):
            out += ["", f"![{caption}](figures/{path.name})"]
    others = sorted({c for s in specs if (c := run_commit(s.outdir)) and c != commit})
    if others or len(done) < len(specs):
        out += ["", f"**Incomplete on this commit:** {len(done)} of {len(specs)} runs done"
                + (f"; runs from other commits: {', '.join(c[:12] for c in others)}"
                   if others else "") + "."]
    stopped = [r for r in done if r.get("status") != "ok"]
    out += [f"- stopped by the watchdog: {r.get('message', '')}" for r in stopped]
    return out + [""]


def report(outroot: Path, only: list[str] | None = None, analyse_only: bool = False,
           workers: int | None = None, progress: bool = True,
           parts: dict[str, Part] | None = None) -> Path:
    """Run the parts named in `only` (all if None; none with `analyse_only`) and write
    OUTROOT/validation.md from every part's finished runs (`parts`: PARTS)."""
    parts = PARTS if parts is None else parts
    unknown = sorted(set(only or ()) - set(parts))
    if unknown:
        raise SceneError(f"report --only {' '.join(unknown)}: unknown part; the parts are "
                         f"{', '.join(parts)}")
    output_folder(outroot, "OUTROOT")
    chosen = [] if analyse_only else (only or list(parts))
    done = {}
    for name, part in parts.items():
        specs = part.specs(outroot)
        if name in chosen:
            run_all(specs, workers, None, progress)
        done[name] = (specs, [finished_row(s) for s in specs])
    commits = Counter(c for specs, rows in done.values() for s, r in zip(specs, rows, strict=True)
                      if r is not None and (c := run_commit(s.outdir)))
    here = git_commit()
    commit = commits.most_common(1)[0][0] if commits else here
    written = "" if here == commit else f" (this file written from checkout `{here or 'unknown'}`)"
    lines = ["# Validation report", "",
             f"Every number below comes from runs of commit `{commit or 'unknown'}`{written}, "
             f"made by `sphwave report` on {time.strftime('%Y-%m-%d')}, on {machine()}. Every "
             "table gives each run's wall time; a part from another commit, or not run, says "
             "so. Measurements from earlier commits, dated, with the seed's tables and the "
             "hard cases' energy budgets: [validation_history.md](validation_history.md).", ""]
    for name, part in parts.items():
        lines += section(part, *done[name], commit, outroot / "figures")
    path = outroot / "validation.md"
    path.write_text("\n".join(lines).rstrip() + "\n", encoding="utf-8")
    return path
