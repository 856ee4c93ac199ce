"""Validation plots by script (matplotlib, Agg): gauges against theory, the plate study."""

from __future__ import annotations

from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from sphwave.analysis.metrics import crest  # noqa: E402
from sphwave.theory.solitary import (  # noqa: E402
    first_order,
    grimshaw,
)


def plot_gauges_vs_theory(outdir: Path, metrics: dict, path: Path) -> Path:
    """eta(t)/H at every gauge with the first-order and Grimshaw waves, crest-aligned."""
    with h5py.File(Path(outdir) / "timeseries.h5") as f:
        x, t, eta = f["gauges/x"][:], f["gauges/time"][:], f["gauges/eta"][:]
    height, depth = metrics["H"], metrics["h"]
    c1, c3 = metrics["celerity_first_order"], metrics["celerity_grimshaw"]  # the scene's g
    fig, axes = plt.subplots(len(x), 1, figsize=(8, 2.4 * len(x)), sharex=True, squeeze=False)
    for j, ax in enumerate(axes[:, 0]):
        cr = crest(t, eta[:, j])
        tau = t - cr.time
        ax.plot(tau, eta[:, j] / height, "k", lw=1.5, label="sphwave")
        ax.plot(tau, first_order(-c1 * tau, height, depth) / height, "--", label="sech$^2$")
        ax.plot(tau, grimshaw(-c3 * tau, height, depth) / height, ":", label="Grimshaw")
        ax.set_ylabel(r"$\eta / H$")
        ax.set_title(f"gauge at x = {x[j]:g} m (crest {cr.height / height:.3f} H)", fontsize=9)
        ax.set_xlim(-4, 4)
    axes[0, 0].legend(fontsize=8)
    axes[-1, 0].set_xlabel("t - t$_{crest}$ (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_plate_study(outroot: Path, positions: list[str]) -> list[Path]:
    """Figs. 9-13 of the seed: eta at gauges I-III, pressure at gauge II and F_z, for A-D."""
    outroot = Path(outroot)
    data = {}
    for pos in positions:
        with h5py.File(outroot / pos / "timeseries.h5") as f:
            data[pos] = {k: f[k][:] for k in ("gauges/time", "gauges/eta", "plate/time",
                                              "plate/pressure_above", "plate/force_z")}
    paths = []
    for j, name in enumerate(("I", "II", "III")):
        fig, ax = plt.subplots(figsize=(8, 3))
        for pos, d in data.items():
            if d["gauges/eta"].shape[1] > j:
                ax.plot(d["gauges/time"], d["gauges/eta"][:, j], label=pos)
        ax.set(xlabel="t (s)", ylabel=r"$\eta$ (m)", title=f"free surface at gauge {name}")
        if ax.lines:
            ax.legend()
        else:  # the scene has fewer than j + 1 gauges
            ax.text(0.5, 0.5, f"these runs have no gauge {name}", ha="center",
                    transform=ax.transAxes)
        fig.tight_layout()
        paths.append(outroot / f"eta_gauge_{name}.png")
        fig.savefig(paths[-1], dpi=120)
        plt.close(fig)
    for key, label, fname in (("plate/pressure_above", "p - p(0) above the plate (Pa)",
                               "pressure_gauge_II.png"),
                              ("plate/force_z", "F$_z$ - F$_z$(0) (N/m)", "force_z.png")):
        fig, ax = plt.subplots(figsize=(8, 3))
        for pos, d in data.items():
            ax.plot(d["plate/time"], d[key] - d[key][0], label=pos)
        ax.set(xlabel="t (s)", ylabel=label)
        ax.legend()
        fig.tight_layout()
        paths.append(outroot / fname)
        fig.savefig(paths[-1], dpi=120)
        plt.close(fig)
    return paths




def plot_wave_train(metrics: dict, t, eta, path: Path) -> Path:
    """A wave train (analysis/wavetrain.py): eta(t) one and three wavelengths from the
    paddle, the mean zero-crossing height along the flume, and the harmonics (regular) or
    Hm0 (irregular, focused) along it."""
    gauges = [g for g in metrics["gauges"] if g.get("waves")]
    xs = [g["x"] for g in metrics["gauges"]]
    fig, axes = plt.subplots(3, 1, figsize=(8, 9))
    for n in (1, 3):
        j = min(range(len(xs)), key=lambda i: abs(xs[i] - n * metrics["wavelength"]))
        axes[0].plot(t, eta[:, j], lw=0.8, label=f"x = {xs[j]:g} m")
    axes[0].set(xlabel="t (s)", ylabel="eta (m)")
    axes[0].legend(loc="upper left")
    target = metrics["target_height"]
    x = [g["x"] for g in gauges]
    axes[1].errorbar(x, [g["mean_height"] / target for g in gauges],
                     [g["height_spread"] / target for g in gauges], fmt="o-", ms=3)
    axes[1].axhline(1.0, color="k", lw=0.8)
    axes[1].set(xlabel="x (m)", ylabel="mean H / target",
                title=f"periods {metrics['periods'][0]:g}-{metrics['periods'][1]:g}")
    if metrics["kind"] == "regular":
        axes[2].plot(x, [g["first_harmonic"] for g in gauges], "o-", ms=3, label="a1")
        axes[2].plot(x, [g["second_harmonic"] for g in gauges], "s-", ms=3, label="a2")
        axes[2].axhline(metrics["stokes_second_harmonic"], color="k", lw=0.8, ls="--",
                        label="a2, Stokes (bound)")
        axes[2].set(ylabel="amplitude (m)")
    else:
        axes[2].plot(x, [g["hm0"] for g in gauges], "o-", ms=3, label="Hm0")
        axes[2].set(ylabel="Hm0 (m)")
    axes[2].set(xlabel="x (m)")
    axes[2].legend()
    fig.suptitle(f"{metrics['scene']}: {metrics['kind']}, dp = {metrics['dp']:g} m")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
