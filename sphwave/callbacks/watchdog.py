"""The instability watchdog: stops a run that goes bad, with a report and its last good state."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numba import njit

from sphwave.io.vtu import write_vtu
from sphwave.particles import FLUID, Particles


class InstabilityError(RuntimeError):
    """The run went bad; the message says where, when and what."""


class Watchdog:
    """Stops a run that goes bad, on by default: a NaN/Inf position, velocity or density, a
    fluid particle's centre more than a quarter spacing behind a solid's surface (the bed,
    the piston's face, the end wall, a plate's faces: Flume.escaped), a density outside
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
        if not _all_finite(p.pos, p.vel, p.rho):
            finite = np.isfinite(p.pos).all(axis=1) & np.isfinite(p.vel).all(axis=1) \
                & np.isfinite(p.rho)
            return "non-finite position, velocity or density", ~finite
        fluid = p.kind == FLUID
        inside = fluid & solver.flume.escaped(p.pos, solver.piston_x())
        if inside.any():
            return self._deepest(solver, inside), inside
        rho0 = solver.eos.rho0
        if _any_fluid_outside(p.rho, p.kind, rho0, self.band):
            off = fluid & (np.abs(p.rho / rho0 - 1.0) > self.band)
            return (f"density outside rho0 (1 +- {self.band:g}) = [{rho0 * (1 - self.band):g}, "
                    f"{rho0 * (1 + self.band):g}] kg/m^3"), off
        if solver.steps > 0 and solver.dt < self.dt_min:
            return (f"time step collapsed to {solver.dt:.3g} s (< time.dt_min = "
                    f"{self.dt_min:g} s)"), np.zeros(p.n, dtype=bool)
        return "", np.zeros(p.n, dtype=bool)

    @staticmethod
    def _deepest(solver, inside: np.ndarray) -> str:
        """Names the deepest of the `inside` particles, its depth and the solid it is in."""
        flume, p = solver.flume, solver.particles
        depth = flume.penetrations(p.pos[inside], solver.piston_x())
        solid, i = np.unravel_index(np.argmax(depth), depth.shape)
        d, dp = depth[solid, i], flume.dp
        return (f"fluid particles entered a solid: the deepest, id {p.pid[inside][i]}, is "
                f"{d * 1e3:.3g} mm ({d / dp:.2f} dp) behind the "
                f"{flume.boundaries[solid].name}'s surface (allowed: "
                f"{flume.ESCAPE_DEPTH:g} dp = {flume.ESCAPE_DEPTH * dp * 1e3:.3g} mm)")

    def __call__(self, sim) -> None:
        s = sim.solver
        what, bad = self.problems(s)
        if not what:
            self.last_good = (s.t, s.steps, s.particles.copy(), s.press.copy())
            return
        raise InstabilityError(self._report(s, what, bad))

    def checkpoint_state(self) -> dict:
        """The last good state, so that a resumed run that trips reports the same one."""
        if self.last_good is None:
            return {}
        t, step, p, press = self.last_good
        return {"t": t, "step": step, "press": press,
                **{f"p_{k}": v for k, v in vars(p).items()}}

    def restore_checkpoint(self, state: dict) -> None:
        if "t" not in state:
            self.last_good = None
            return
        arrays = {k[2:]: v for k, v in state.items() if k.startswith("p_")}
        self.last_good = (float(state["t"]), int(state["step"]), Particles(**arrays),
                          state["press"])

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
        t, step, p, press = self.last_good
        path = Path(self.directory) / "last_good_state.vtu"
        write_vtu(path, p.pos, p.vel, press, p.rho, p.mass, p.kind, p.pid,
                  {"time": t, "step": float(step), "smoothing_length": s.kernel.h,
                   "kernel": float(s.kernel.kind), "dp": s.flume.dp, "depth": s.flume.depth})
        return str(path)


# The per-check fast paths (every 10 steps): one pass, no temporaries; the masks that name
# the bad particles are built only when a check fails. In NumPy the checks cost 5 % of the
# main job's step (2026-12-20).
@njit(cache=True)
def _all_finite(pos, vel, rho) -> bool:
    """Whether every position, velocity and density is finite."""
    for i in range(rho.shape[0]):
        if not (np.isfinite(pos[i, 0]) and np.isfinite(pos[i, 1]) and np.isfinite(vel[i, 0])
                and np.isfinite(vel[i, 1]) and np.isfinite(rho[i])):
            return False
    return True


@njit(cache=True)
def _any_fluid_outside(rho, kind, rho0: float, band: float) -> bool:
    """Whether some fluid density is outside rho0 (1 +- band), by the mask's own test."""
    for i in range(rho.shape[0]):
        if kind[i] == FLUID and abs(rho[i] / rho0 - 1.0) > band:
            return True
    return False
