"""Scheduled callbacks: in-run gauges, diagnostics, progress and the instability watchdog."""

from __future__ import annotations

import math
import sys
import time

import numpy as np

from sphwave.io.timeseries import TimeSeriesFile
from sphwave.particles import FLUID
from sphwave.probes import Interpolator


def interpolator(solver) -> Interpolator:
    p = solver.particles
    return Interpolator(p.pos, p.rho, p.mass, p.kind, solver.kernel, solver.flume.plate,
                        solver.flume.plate_top())


class GaugeSampler:
    """Free-surface elevation eta = z_surface - h at each gauge x -> /gauges/{time,eta}."""

    def __init__(self, x: tuple[float, ...], series: TimeSeriesFile, schedule) -> None:
        self.x = tuple(x)
        self.series = series
        self.schedule = schedule
        series.set_static("gauges/x", np.array(self.x), "m")

    def __call__(self, sim) -> None:
        s = sim.solver
        interp = interpolator(s)
        eta = [interp.free_surface(x) - s.flume.depth for x in self.x]
        self.series.append("gauges", {"time": s.t, "eta": np.array(eta)},
                           {"time": "s", "eta": "m"})


class Diagnostics:
    """Mass, energies, dt, max speed, density range, escaped particles and the deepest
    penetration of the fluid into a solid (Flume.penetration) -> /diagnostics."""

    UNITS = {"time": "s", "dt": "s", "mass": "kg/m", "kinetic_energy": "J/m",
             "potential_energy": "J/m", "elastic_energy": "J/m", "wall_elastic_energy": "J/m",
             "max_speed": "m/s", "rho_min": "kg/m^3",
             "rho_max": "kg/m^3", "outside": "1", "max_penetration": "m"}

    def __init__(self, series: TimeSeriesFile, schedule) -> None:
        self.series = series
        self.schedule = schedule

    def __call__(self, sim) -> None:
        s = sim.solver
        p = s.particles
        f = p.kind == FLUID
        m, v, rho = p.mass[f], p.vel[f], p.rho[f]
        speed2 = (v * v).sum(axis=1)
        row = {
            "time": s.t, "dt": s.dt, "mass": math.fsum(m),  # exact, whatever the order
            "kinetic_energy": 0.5 * (m * speed2).sum(),
            "potential_energy": (m * s.gravity * p.pos[f, 1]).sum(),
            # the compression energy, sum m e(rho) (eos.py), of the fluid and of the walls
            "elastic_energy": (m * s.eos.elastic_energy(rho)).sum(),
            "wall_elastic_energy": (p.mass[~f] * s.eos.elastic_energy(p.rho[~f])).sum(),
            "max_speed": math.sqrt(speed2.max()), "rho_min": rho.min(), "rho_max": rho.max(),
            "outside": float(s.flume.outside(p.pos[f], s.piston_x()).sum()),
            # the deepest fluid centre behind any solid surface: a slow leak shows here long
            # before the watchdog's test (past the first layer of boundary particles) trips
            "max_penetration": float(s.flume.penetration(p.pos[f], s.piston_x()).max()),
        }
        self.series.append("diagnostics", row, self.UNITS)


class Progress:
    """One status line: simulated time, steps, particle-steps/s and the ETA."""

    def __init__(self, schedule, stream=None, label: str = "") -> None:
        self.schedule = schedule
        self.stream = stream or sys.stderr
        self.label = f"{label} " if label else ""
        self.start = time.perf_counter()
        self.start_steps = 0

    def __call__(self, sim) -> None:
        s = sim.solver
        wall = time.perf_counter() - self.start
        if s.steps == 0:
            self.start = time.perf_counter()
            return
        rate = (s.steps - self.start_steps) * s.particles.n / max(wall, 1e-9)
        frac = s.t / sim.stop_time
        eta = wall * (1.0 - frac) / frac if frac > 0 else math.inf
        bar = "#" * int(30 * frac)
        line = (f"{self.label}[{bar:<30}] t = {s.t:8.4f}/{sim.stop_time:g} s  step {s.steps:7d}  "
                f"dt {s.dt:.2e} s  {rate / 1e6:5.2f} M particle-steps/s  ETA {_hms(eta)}")
        tty = getattr(self.stream, "isatty", lambda: False)()
        self.stream.write(("\r" + line) if tty else (line + "\n"))
        self.stream.flush()

    def close(self, sim) -> None:
        self(sim)
        if getattr(self.stream, "isatty", lambda: False)():
            self.stream.write("\n")


def _hms(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "--:--"
    m, s = divmod(int(seconds), 60)
    h, m = divmod(m, 60)
    return f"{h:d}:{m:02d}:{s:02d}"


class InstabilityError(RuntimeError):
    """The run went bad; the message says where, when and what."""


class Watchdog:
    """Stops a run that goes bad, on by default: a NaN/Inf position, velocity or density, a
    fluid particle out of the tank or inside the plate, a density outside
    [rho0 (1 - band), rho0 (1 + band)], or dt below time.dt_min. It keeps a copy of the
    last state that passed, writes it as `last_good_state.vtu` in `directory` when it trips,
    and raises InstabilityError naming the step, the time, the worst particles and their
    neighbourhood."""

    def __init__(self, schedule, dt_min: float, directory=None, band: float = 0.3) -> None:
        self.schedule = schedule
        self.dt_min = dt_min
        self.directory = directory
        self.band = band
        self.last_good = None  # (time, step, Particles, pressure)

    def problems(self, solver) -> tuple[str, np.ndarray]:
        """What is wrong (empty if nothing) and a per-particle badness mask."""
        p = solver.particles
        finite = np.isfinite(p.pos).all(axis=1) & np.isfinite(p.vel).all(axis=1) \
            & np.isfinite(p.rho)
        if not finite.all():
            return "non-finite position, velocity or density", ~finite
        fluid = p.kind == FLUID
        out = fluid & (solver.flume.outside(p.pos, solver.piston_x())
                       | solver.flume.in_plate(p.pos))
        if out.any():
            return "fluid particles left the tank or entered a solid", out
        rho0 = solver.eos.rho0
        off = fluid & (np.abs(p.rho / rho0 - 1.0) > self.band)
        if off.any():
            return (f"density outside rho0 (1 +- {self.band:g}) = [{rho0 * (1 - self.band):g}, "
                    f"{rho0 * (1 + self.band):g}] kg/m^3"), off
        if solver.steps > 0 and solver.dt < self.dt_min:
            return (f"time step collapsed to {solver.dt:.3g} s (< time.dt_min = "
                    f"{self.dt_min:g} s)"), np.zeros(p.n, dtype=bool)
        return "", np.zeros(p.n, dtype=bool)

    def __call__(self, sim) -> None:
        s = sim.solver
        what, bad = self.problems(s)
        if not what:
            self.last_good = (s.t, s.steps, s.particles.copy(), s.press.copy())
            return
        raise InstabilityError(self._report(s, what, bad))

    def _report(self, s, what: str, bad: np.ndarray) -> str:
        p = s.particles
        lines = [f"{what} at step {s.steps}, t = {s.t:.6g} s ({int(bad.sum())} particles)"]
        for i in np.flatnonzero(bad)[:3]:
            lines.append(f"  particle id {p.pid[i]}: x = {p.pos[i, 0]:.4g}, z = {p.pos[i, 1]:.4g}"
                         f" m, u = ({p.vel[i, 0]:.3g}, {p.vel[i, 1]:.3g}) m/s, rho = "
                         f"{p.rho[i]:.6g}; {self._neighbourhood(s, i)}")
        if self.last_good is not None and self.directory is not None:
            path = self._write_last_good(s)
            lines.append(f"  last good state (t = {self.last_good[0]:.6g} s, step "
                         f"{self.last_good[1]}) written to {path}")
        return "\n".join(lines)

    @staticmethod
    def _neighbourhood(s, i: int) -> str:
        p = s.particles
        d = np.hypot(*(p.pos - p.pos[i]).T)
        near = (d < 2.0 * s.kernel.h) & (np.arange(p.n) != i)
        if not np.isfinite(p.pos[i]).all() or not near.any():
            return "no neighbours within 2h"
        return (f"{int(near.sum())} neighbours within 2h ({int((p.kind[near] != FLUID).sum())}"
                f" boundary), their rho in [{p.rho[near].min():.6g}, {p.rho[near].max():.6g}],"
                f" max speed {np.hypot(*p.vel[near].T).max():.3g} m/s")

    def _write_last_good(self, s) -> str:
        from pathlib import Path

        from sphwave.io.vtu import write_vtu

        t, step, p, press = self.last_good
        path = Path(self.directory) / "last_good_state.vtu"
        write_vtu(path, p.pos, p.vel, press, p.rho, p.mass, p.kind, p.pid,
                  {"time": t, "step": float(step), "smoothing_length": s.kernel.h,
                   "kernel": float(s.kernel.kind), "dp": s.flume.dp, "depth": s.flume.depth})
        return str(path)


class PlateProbes:
    """Pressure just above and below the plate at x_probe, and the vertical force per unit
    width F_z = integral over the plate of (p_below - p_above) dx -> /plate.

    Pressures are interpolated (first-order MLS, probes.py) on each effective face, from the
    fluid on that face's side, at every plate column; F_z is their midpoint-rule integral.
    A plate resting on the bed has no fluid below: p_below is 0 there (F_z = -int p_above)."""

    UNITS = {"time": "s", "pressure_above": "Pa", "pressure_below": "Pa",
             "force_z": "N/m"}

    def __init__(self, solver, series: TimeSeriesFile, schedule, x_probe: float) -> None:
        fl = solver.flume
        x0, x1, _, _ = fl.plate_box
        self.columns = np.arange(x0, x1 + 0.5 * fl.dp, fl.dp)
        self.x_probe = x_probe
        self.on_bed = fl.plate is None
        bottom, top = fl.plate_faces
        self.z_above = top
        self.z_below = bottom
        self.series = series
        self.schedule = schedule
        series.set_static("plate/x_probe", np.array(x_probe), "m")
        series.set_static("plate/faces", np.array(fl.plate_faces), "m")

    def __call__(self, sim) -> None:
        s = sim.solver
        interp = interpolator(s)
        xs = np.append(self.columns, self.x_probe)
        above = np.nan_to_num(interp.field(s.press, xs, self.z_above))
        below = np.zeros_like(above) if self.on_bed else np.nan_to_num(
            interp.field(s.press, xs, self.z_below))
        force = float(((below - above)[:-1]).sum() * s.flume.dp)
        self.series.append("plate", {"time": s.t, "pressure_above": above[-1],
                                     "pressure_below": below[-1], "force_z": force}, self.UNITS)


class EnergyBudget:
    """Work done by the piston against the fluid, W = int F_x u_p dt, beside the fluid's
    kinetic and potential energy -> /energy. F_x per unit width is the pressure integrated up
    the piston face, interpolated (first-order MLS) half a spacing in front of it; W is
    accumulated by the trapezoidal rule. Whatever W - (dKE + dPE) is left is dissipated."""

    UNITS = {"time": "s", "kinetic": "J/m", "potential": "J/m", "piston_work": "J/m",
             "piston_force": "N/m"}

    def __init__(self, series: TimeSeriesFile, schedule) -> None:
        self.series = series
        self.schedule = schedule
        self._last = None  # (t, F u)
        self.work = 0.0

    def __call__(self, sim) -> None:
        s = sim.solver
        p = s.particles
        dp = s.flume.dp
        zs = dp * (0.5 + np.arange(round(s.flume.height / dp)))
        face = s.piston_x() + 0.5 * dp  # the piston's first layer sits at X(t) - dp/2
        press = np.nan_to_num(interpolator(s).field(s.press, np.full_like(zs, face), zs))
        force = float(np.clip(press, 0.0, None).sum() * dp)  # no suction on a free surface
        power = force * (s.piston.velocity(s.t) if s.piston else 0.0)
        if self._last is not None:
            self.work += 0.5 * (power + self._last[1]) * (s.t - self._last[0])
        self._last = (s.t, power)
        f = p.kind == FLUID
        m = p.mass[f]
        row = {"time": s.t, "kinetic": 0.5 * float((m * (p.vel[f] ** 2).sum(axis=1)).sum()),
               "potential": float((m * s.gravity * p.pos[f, 1]).sum()),
               "piston_work": self.work, "piston_force": force}
        self.series.append("energy", row, self.UNITS)
