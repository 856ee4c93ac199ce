"""Damped settling before t = 0: the particles relax into the equilibrium of the discrete
equations before the clock starts.

A lattice start with hydrostatic densities is not that equilibrium: at the free surface and
at the walls the kernel is cut off, and the particles there feel a net force. In the 1 m
still tank at 10 particles per depth the surface particle at each wall drops by one spacing
in the first 0.25 s, at 2.3 % of sqrt(g h), and the sound waves it sends out keep the
speed near 1 % for a second (docs/validation_history.md, Still water).

Settling runs the same solver with the piston held and the fluid velocity damped after
every step, v <- v / (1 + dt / tau) (implicit, so stable for any dt), tau = 4 h / c0, the
period of the column's lowest sound mode. Then the fluid is set at rest and the clock and
step count start from zero. It is the relaxation a user would otherwise do by hand with a
separate still-water run; the run after it is the undamped scene.
"""

from __future__ import annotations

from sphwave.particles import FLUID, MOVING
from sphwave.schedules import IterationInterval
from sphwave.simulation import Scheduled, Simulation
from sphwave.solver import Solver


class VelocityDamping:
    """After every step, v <- v / (1 + dt / tau) for the fluid, where the solver keeps its
    state (`on_device`: the Simulation need not bring a GPU's state back for it)."""

    on_device = True

    def __init__(self, tau: float) -> None:
        self.schedule = IterationInterval(1)
        self.tau = tau

    def __call__(self, sim: Simulation) -> None:
        sim.solver.damp_fluid(1.0 + sim.solver.dt / self.tau)


def settle(solver: Solver, duration: float, tau: float,
           callbacks: dict[str, Scheduled] | None = None, max_steps: int | None = None) -> int:
    """Run `duration` seconds of damped settling (at most `max_steps` steps) with the piston
    held at its start, then set the fluid at rest and the clock to t = 0. `callbacks` (a
    watchdog, a progress line) run during it. Returns the number of settling steps."""
    solver.piston.hold(0.0)  # move_boundaries leaves it at its start
    solver.sync_host()
    p = solver.particles
    p.vel[p.kind == MOVING] = 0.0
    solver.host_changed()
    sim = Simulation(solver, duration, max_steps)
    sim.callbacks.update(callbacks or {})
    sim.callbacks["damping"] = VelocityDamping(tau)
    try:
        sim.run()
    finally:
        solver.piston.release()
    steps = solver.steps
    p = solver.particles  # (the run ended with the host arrays current)
    p.vel[p.kind == FLUID] = 0.0
    solver.host_changed()
    solver.t, solver.steps, solver.dt = 0.0, 0, 0.0
    solver.move_boundaries(0.0)
    solver.rates()  # the rates at t = 0 see the fluid at rest
    return steps
