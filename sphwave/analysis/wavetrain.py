"""`sphwave waves OUTDIR`: the wave train a run's gauges recorded, against its paddle's
target (analysis/waves.py for the statistics, theory/ for the targets).

At each gauge x the analysis window holds the paddle's periods `first` to `last` (5 to 15
by default) as they pass x: t from x / c_g + first T to x / c_g + last T, c_g the linear
group velocity at the (peak) period T; the wave front travels at c_g, so the earlier waves
are the ramp's. Each gauge gets its zero-crossing waves' mean height and period, Hm0 and
Tp from Welch's spectrum, and for a regular wave the amplitudes of its first and second
harmonics (the bound second harmonic of Stokes' wave beside them). An irregular sea repeats
after 1 / df (theory/spectra.py): its window is one such repeat, from x / c_g + (ramp + 1)
Tp on, over which Hm0 = 4 std(eta) has no sampling scatter, and Tp is Young's weighted
peak of that window's periodogram, whose bins are the components themselves. Three gauges give the
incident and reflected waves (Mansard & Funke) and Kr; a focused group, its largest crest
at the gauge nearest the focus, beside the linear sum and the linear sum with its bound
second-order waves (theory/second_order.py). The paddle is first order, so it also sheds
free second-order waves that theory leaves out.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import h5py
import numpy as np

from sphwave.analysis.validate import gauge_records
from sphwave.analysis.waves import (
    complex_amplitude,
    harmonics,
    hm0_tp,
    mansard_funke,
    spectrum,
    split,
    zero_crossing_waves,
)
from sphwave.scene import SceneError, Wavemaker, piston_motion
from sphwave.theory.linear import stokes_second_harmonic, wavenumber
from sphwave.theory.second_order import elevation
from sphwave.theory.spectra import components, newwave

TRAINS = ("regular", "irregular", "focused")


def group_velocity(period: float, depth: float, gravity: float) -> float:
    """c_g = c / 2 (1 + 2 kh / sinh 2kh)."""
    omega = 2.0 * math.pi / period
    k = wavenumber(omega, depth, gravity)
    return 0.5 * omega / k * (1.0 + 2.0 * k * depth / math.sinh(2.0 * k * depth))


def _target(w) -> float:
    return w.crest if w.kind == "focused" else w.height


def wave_metrics(outdir: str | Path, periods: tuple[float, float] = (5.0, 15.0),
                 trio: tuple[float, float, float] | None = None) -> dict:
    """The statistics above for every gauge of a run with a regular, irregular or focused
    wavemaker; `trio`: three gauges' x for the reflection analysis."""
    outdir = Path(outdir)
    scene, x, t, eta = gauge_records(outdir)
    w = scene.wavemaker
    if w.kind not in TRAINS:
        raise SceneError(f"{outdir}: wavemaker.kind = {w.kind!r}: `waves` analyses wave "
                         f"trains ({', '.join(TRAINS)}); for a solitary wave use `sphwave "
                         "validate`")
    first, last = periods
    if not 0.0 <= first < last:
        raise SceneError(f"--periods {first:g} {last:g}: need 0 <= FIRST < LAST")
    depth, g, period = scene.domain.depth, scene.fluid.gravity, w.period
    cg = group_velocity(period, depth, g)
    omega = 2.0 * math.pi / period
    k = wavenumber(omega, depth, g)
    out = {"scene": scene.name, "kind": w.kind, "dp": scene.resolution.dp, "h": depth,
           "period": period, "target_height": _target(w), "group_velocity": cg,
           "wavelength": 2.0 * math.pi / k, "periods": [first, last], "gauges": []}
    if w.kind == "regular":
        out["order"] = w.order
        out["stokes_second_harmonic"] = stokes_second_harmonic(w.height, depth, k)
    for j, xj in enumerate(x):
        if w.kind == "irregular":
            repeat = 1.0 / components(period, w.components)[1]
            out["repeat"] = repeat
            out["gauges"].append(_sea_gauge(t, eta[:, j], float(xj), cg, period, w.ramp,
                                            repeat))
            continue
        out["gauges"].append(_gauge(t, eta[:, j], float(xj), cg, period, first, last,
                                    w.kind == "regular"))
    if trio is not None:
        out["reflection"] = _reflection(outdir, scene, x, t, eta, trio, cg, period, first,
                                        last)
    if w.kind == "focused":
        j = int(np.argmin(abs(x - w.focus_x)))
        top = int(np.nanargmax(eta[:, j]))
        out["focus"] = {"x": float(x[j]), "crest": float(eta[top, j]),
                        "time": float(t[top]), "linear_crest": w.crest,
                        "focus_t": w.focus_t, "focus_x": w.focus_x,
                        "second_order_crest": second_order_crest(w, depth, g, float(x[j]))}
    return out


def second_order_crest(w: Wavemaker, depth: float, gravity: float, x: float) -> float:
    """The largest eta1 + eta2 at x within a peak period of focus_t of the focused group's
    linear components (theory/spectra.newwave) and their bound waves
    (theory/second_order.py), sampled at Tp / 2000."""
    f, a = newwave(w.crest, w.period, w.gamma, w.components)
    omega = 2.0 * np.pi * f
    k = wavenumber(omega, depth, gravity)
    t = w.focus_t + w.period * np.linspace(-1.0, 1.0, 4001)
    eta1, eta2 = elevation(a, omega, omega * w.focus_t - k * w.focus_x, depth, x, t, gravity)
    return float((eta1 + eta2).max())


def _window(t: np.ndarray, xj: float, cg: float, period: float, first: float, last: float
            ) -> np.ndarray:
    t0 = xj / cg + first * period
    return (t >= t0) & (t <= min(xj / cg + last * period, t[-1]))


def _gauge(t, e, xj, cg, period, first, last, regular: bool) -> dict:
    m = _window(t, xj, cg, period, first, last) & np.isfinite(e)
    row: dict = {"x": xj, "window": [float(t[m][0]), float(t[m][-1])] if m.any() else None}
    waves = zero_crossing_waves(t[m], e[m]) if m.sum() > 8 else None
    if waves is None or len(waves.height) < 2:
        return row | {"waves": 0}
    f, s = spectrum(t[m], e[m])
    hm0, tp = hm0_tp(f, s)
    third = max(1, len(waves.height) // 3)
    row |= {"waves": len(waves.height), "mean_height": float(waves.height.mean()),
            "height_spread": float(waves.height.std()), "mean_period": float(waves.period.mean()),
            "hm0": hm0, "tp": tp,
            # the envelope's growth: the last third's mean height over the first third's
            "growth": float(waves.height[-third:].mean() / waves.height[:third].mean())}
    if regular:
        a1, a2 = harmonics(t[m], e[m], 2.0 * math.pi / period)
        row |= {"first_harmonic": float(a1), "second_harmonic": float(a2)}
    return row


def _sea_gauge(t, e, xj, cg, period, ramp, repeat) -> dict:
    t0 = xj / cg + (ramp + 1.0) * period
    m = (t >= t0) & (t < t0 + repeat) & np.isfinite(e)
    row: dict = {"x": xj, "window": [t0, t0 + repeat]}
    if t[-1] < t0 + repeat - 2.0 * (t[1] - t[0]):
        return row | {"waves": 0, "short": f"the record ends at {t[-1]:.4g} s, before "
                      f"{t0 + repeat:.4g} s"}
    waves = zero_crossing_waves(t[m], e[m])
    seg = e[m] - e[m].mean()
    power = np.abs(np.fft.rfft(seg)) ** 2
    f = np.fft.rfftfreq(seg.size, float(np.median(np.diff(t[m]))))
    return row | {"waves": len(waves.height), "mean_height": float(waves.height.mean()),
                  "height_spread": float(waves.height.std()),
                  "mean_period": float(waves.period.mean()), "hm0": 4.0 * float(seg.std()),
                  "tp": hm0_tp(f, power)[1]}


def _reflection(outdir, scene, x, t, eta, trio, cg, period, first, last) -> dict:
    """Mansard & Funke from three gauges: for a regular wave at its frequency alone (the
    amplitudes fitted by least squares over the window), with the paddle's own reflection
    Kr_paddle = |Z_I - Z_target| / |Z_R|, what the rightward wave holds beyond the target
    per unit of the leftward wave that reached the paddle (without a damping zone: with one,
    next to nothing comes back); else over 0.5-1.5 fp."""
    depth, g = scene.domain.depth, scene.fluid.gravity
    if len(set(trio)) < 3:
        raise SceneError(f"--reflection {' '.join(f'{v:g}' for v in trio)}: three distinct "
                         "gauges are needed (Mansard & Funke fit two waves to three records)")
    cols = []
    for xp in trio:
        hits = np.flatnonzero(np.isclose(x, xp, atol=1e-9))
        if hits.size == 0:
            raise SceneError(f"--reflection {' '.join(f'{v:g}' for v in trio)}: {xp:g} is not "
                             f"a gauge of {outdir}; allowed: {', '.join(f'{v:g}' for v in x)}")
        cols.append(int(hits[0]))
    m = _window(t, max(trio), cg, period, first, last)
    if m.sum() < 16:
        raise SceneError(f"--reflection: the record at {max(trio):g} m holds {int(m.sum())} "
                         "samples in the window; run longer or pick gauges nearer the paddle")
    xs = np.array(trio) - trio[0]
    out: dict = {"gauges": list(trio)}
    if scene.wavemaker.kind == "regular":
        omega = 2.0 * math.pi / period
        b = np.array([complex_amplitude(t[m], eta[m, c], omega) for c in cols])
        zi, zr = split(b, xs, wavenumber(omega, depth, g))
        out |= {"kr": abs(zr) / abs(zi), "incident_height": 2.0 * abs(zi),
                "reflected_height": 2.0 * abs(zr)}
        if scene.damping is not None:  # nothing comes back to the paddle to reflect
            return out
        motion = piston_motion(scene)
        train = getattr(motion, "target", motion)
        zt = complex_amplitude(t[m], [train.surface(trio[0], s, depth, g) for s in t[m]], omega)
        return out | {"target_height": 2.0 * abs(zt), "kr_paddle": abs(zi - zt) / abs(zr)}
    r = mansard_funke(t[m], eta[m][:, cols].T, np.array(trio), depth,
                      (0.5 / period, 1.5 / period), g)
    peak = int(np.argmax(abs(r.incident)))
    return out | {"kr": r.kr, "incident_height": 2.0 * float(abs(r.incident[peak])),
                  "reflected_height": 2.0 * float(abs(r.reflected[peak]))}


def write_waves(outdir: str | Path, periods=(5.0, 15.0), trio=None) -> tuple[dict, Path]:
    """waves.json and waves.png in OUTDIR."""
    from sphwave.analysis.plots import plot_wave_train

    outdir = Path(outdir)
    metrics = wave_metrics(outdir, periods, trio)
    (outdir / "waves.json").write_text(json.dumps(metrics, indent=2))
    with h5py.File(outdir / "timeseries.h5", "r") as f:
        t, eta = f["gauges/time"][:], f["gauges/eta"][:]
    return metrics, plot_wave_train(metrics, t, eta, outdir / "waves.png")


def summary(m: dict) -> str:
    lines = [f"{m['scene']}: {m['kind']} wave, T = {m['period']:g} s, target {m['target_height']:g}"
             f" m, L = {m['wavelength']:.4g} m, periods {m['periods'][0]:g}-{m['periods'][1]:g}",
             "  x (m)   waves  mean H (m)  H/target  mean T (s)  Hm0 (m)   Tp (s)"
             + ("   a1 (m)    a2 (m)" if m["kind"] == "regular" else "")]
    for gj in m["gauges"]:
        if not gj.get("waves"):
            lines.append(f"  {gj['x']:6.3f}  no whole wave in the window")
            continue
        row = (f"  {gj['x']:6.3f}  {gj['waves']:5d}  {gj['mean_height']:.4g}    "
               f"{gj['mean_height'] / m['target_height']:.4f}    {gj['mean_period']:.4g}    "
               f"{gj['hm0']:.4g}   {gj['tp']:.4g}")
        if "first_harmonic" in gj:
            row += f"   {gj['first_harmonic']:.4g}   {gj['second_harmonic']:.3g}"
        lines.append(row)
    if "stokes_second_harmonic" in m:
        lines.append(f"  Stokes' bound second harmonic: {m['stokes_second_harmonic']:.3g} m")
    if r := m.get("reflection"):
        lines.append(f"  reflection (Mansard & Funke, gauges {r['gauges']}): Kr = {r['kr']:.4f}, "
                     f"incident H = {r['incident_height']:.4g} m")
        if "kr_paddle" in r:
            lines.append(f"  the paddle's own reflection: {r['kr_paddle']:.4f} (incident beyond "
                         f"the target {r['target_height']:.4g} m, per unit reflected)")
    if fo := m.get("focus"):
        lines.append(f"  focus: largest crest {fo['crest']:.4g} m at t = {fo['time']:.4g} s "
                     f"(x = {fo['x']:g}); linear {fo['linear_crest']:g} m at {fo['focus_t']:g} s, "
                     f"with the bound second order {fo['second_order_crest']:.4g} m")
    return "\n".join(lines)
