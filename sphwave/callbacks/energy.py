"""The piston's work against the fluid, beside the fluid's energy."""

from __future__ import annotations

import numpy as np

from sphwave.io.timeseries import TimeSeriesFile
from sphwave.probes import Cloud, energies, piston_force


class EnergyBudget:
    """Work done by the piston against the fluid, W = int F_x u_p dt, beside the fluid's
    kinetic and potential energy -> /energy. F_x is probes.piston_force; W is accumulated
    by the trapezoidal rule. Whatever W - (dKE + dPE) is left is dissipated. The paddle's
    displacement X(t) and velocity dX/dt (sphwave/wavemakers/) are recorded beside them."""

    UNITS = {"time": "s", "kinetic": "J/m", "potential": "J/m", "piston_work": "J/m",
             "piston_force": "N/m", "piston_x": "m", "piston_u": "m/s"}

    def __init__(self, series: TimeSeriesFile, schedule) -> None:
        self.series = series
        self.schedule = schedule
        self._last = None  # (t, F u)
        self.work = 0.0

    def __call__(self, sim) -> None:
        s = sim.solver
        p, fl = s.particles, s.flume
        force = piston_force(Cloud.of_solver(s), s.kernel, s.press, s.piston_x(), fl.dp,
                             fl.height)
        power = force * s.piston.velocity(s.t)
        if self._last is not None:
            self.work += 0.5 * (power + self._last[1]) * (s.t - self._last[0])
        self._last = (s.t, power)
        kinetic, potential = energies(p.pos, p.vel, p.mass, p.kind, s.gravity)
        row = {"time": s.t, "kinetic": kinetic, "potential": potential,
               "piston_work": self.work, "piston_force": force, "piston_x": s.piston_x(),
               "piston_u": s.piston.velocity(s.t)}
        self.series.append("energy", row, self.UNITS)

    def checkpoint_state(self) -> dict:
        last = () if self._last is None else self._last
        return {"work": self.work, "last": np.array(last, dtype=np.float64)}

    def restore_checkpoint(self, state: dict) -> None:
        self.work = float(state["work"])
        last = state["last"]
        self._last = (float(last[0]), float(last[1])) if len(last) else None
