"""Run a scene: build the solver, settle it if the scene asks, attach the standard writers
and callbacks, write outputs.

outputs/<name>/: scene.resolved.toml, particles_NNNNNN.vtu + particles.pvd, timeseries.h5.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import tomli_w

from sphwave.build import build_solver, solver_class
from sphwave.callbacks import (
    ActiveAbsorption,
    Diagnostics,
    EnergyBudget,
    GaugeSampler,
    PlateProbes,
    Progress,
    RunupProbe,
    SensorSampler,
    Watchdog,
)
from sphwave.checkpoint import NAME as CHECKPOINT
from sphwave.checkpoint import Checkpointer, restore
from sphwave.io.folders import output_folder
from sphwave.io.timeseries import TimeSeriesFile
from sphwave.provenance import provenance
from sphwave.scene import Scene, scene_to_dict, write_resolved
from sphwave.schedules import IterationInterval, Never, TimeInterval, WallTimeInterval
from sphwave.sensors import place_sensors
from sphwave.settling import settle
from sphwave.simulation import Simulation
from sphwave.wavemakers.absorbing import AbsorbingPiston
from sphwave.writers import TimeSeriesWriter, VTUSeries


def make_simulation(scene: Scene, outdir: str | Path, max_steps: int | None = None,
                    progress: bool = True, resume: bool = False,
                    device: str = "cpu") -> Simulation:
    """A Simulation of `scene` writing into `outdir` (created; the resolved scene first).
    `resume`: go on from `outdir`'s checkpoint instead (checkpoint.py); run it with
    `sim.run(resumed=True)`. `device`: "cpu" or "cuda" (build.solver_class)."""
    solver_class(device)  # refused before anything is written
    outdir = output_folder(outdir)
    origin = provenance()
    solver = build_solver(scene, device)
    sensors = None  # placed before anything is written: a sensor off every face is refused
    if scene.probes is not None:
        sensors = place_sensors(solver.flume, scene.probes.points, scene.probes.size)
    if not resume:
        write_resolved(scene, outdir / "scene.resolved.toml", origin)
    if scene.time.settle > 0.0 and not resume:
        watch = {"watchdog": Watchdog(IterationInterval(10), scene.time.dt_min, outdir)}
        if progress:
            watch["progress"] = Progress(WallTimeInterval(1.0), label="settling")
        tau = 4.0 * scene.domain.depth / solver.eos.c0  # the column's lowest sound mode
        settle(solver, scene.time.settle, tau, watch, max_steps)  # --max-steps bounds it too
    sim = Simulation(solver, scene.time.end, max_steps)
    series = TimeSeriesFile(outdir / "timeseries.h5")
    series.attrs.update({"scene": scene.name, "dp": scene.resolution.dp,
                         "smoothing_length": solver.kernel.h, "depth": scene.domain.depth,
                         **origin})
    sample = TimeInterval(scene.gauges.interval if scene.gauges else 0.01)
    sim.callbacks["watchdog"] = Watchdog(IterationInterval(10), scene.time.dt_min, outdir)
    sim.callbacks["diagnostics"] = Diagnostics(series, replace(sample))
    if scene.gauges is not None:
        sim.callbacks["gauges"] = GaugeSampler(scene.gauges.x, series, replace(sample))
    if scene.plate is not None:  # pressures at the plate's middle (gauge II in the seed)
        middle = scene.plate.start + 0.5 * scene.plate.length
        sim.callbacks["plate"] = PlateProbes(solver, series, replace(sample), middle)
    if sensors is not None:
        every = scene.probes.interval
        sim.callbacks["probes"] = SensorSampler(
            sensors, series, TimeInterval(every) if every > 0 else IterationInterval(1))
    sim.callbacks["runup"] = RunupProbe(solver.flume, series, replace(sample))
    if isinstance(solver.piston.motion, AbsorbingPiston):  # corrects the paddle every step
        sim.callbacks["absorption"] = ActiveAbsorption(solver.piston.motion, series,
                                                       IterationInterval(1))
    if solver.piston.motion is not None:
        sim.callbacks["energy"] = EnergyBudget(series, IterationInterval(5))
    if progress:
        sim.callbacks["progress"] = Progress(WallTimeInterval(1.0))
    if scene.output.vtu:
        sim.writers["vtu"] = VTUSeries(outdir, TimeInterval(scene.output.interval))
    sim.writers["timeseries"] = TimeSeriesWriter(series, TimeInterval(scene.output.interval))
    every = scene.output.checkpoint
    sim.writers["checkpoint"] = Checkpointer(  # last: it saves what the others did
        outdir, WallTimeInterval(every) if every > 0 else Never(),
        tomli_w.dumps(scene_to_dict(scene)))
    if resume:
        restore(sim, outdir / CHECKPOINT)
        series.attrs["resumed_from_step"] = solver.steps
        if "progress" in sim.callbacks:
            sim.callbacks["progress"].resumed(solver.steps)
    return sim
