"""Post-processing of a run's output directory: gauges and probes from the VTU snapshots.

    out = load_output("outputs/solitary_plate")
    g = extract_gauges(out.directory, x=[6, 10, 14], points=[(10.0, 0.05)],
                       sensors=[(30.0, 0.1)], sensor_size=0.005)
    write_gauges(g, "gauges_post.csv")

The probes are the run's own (probes.py, with the run's kernel, solids and cell grid), so
what is taken from the files matches what the run recorded at the same times: the gauges to
round-off, the plate's force to 1e-9 (tests/test_postprocess.py).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import h5py
import meshio
import numpy as np

from sphwave.build import build_geometry, solids_of
from sphwave.geometry import Flume
from sphwave.io.vtu import Snapshot, read_pvd, read_vtu
from sphwave.kernels import Kernel, make_kernel
from sphwave.neighbors import CellGrid
from sphwave.particles import FLUID
from sphwave.probes import (
    Cloud,
    field,
    free_surface,
    plate_pressures,
    sensor_pressures,
    volume_surface,
)
from sphwave.runup import face_readings
from sphwave.scene import Scene, SceneError, load_scene
from sphwave.scheme import Solids
from sphwave.sensors import place_sensors
from sphwave.solver import flume_grid

UNITS = {"time": "s", "x": "m", "eta": "m", "eta_volume": "m", "points": "m", "pressure": "Pa",
         "sensors": "m", "sensor_pressure": "Pa",
         "velocity_x": "m/s", "velocity_z": "m/s", "force_z": "N/m", "pressure_above": "Pa",
         "pressure_below": "Pa", "runup": "m", "runup_x": "m",
         "contact": "m", "contact_x": "m"}
_POINT_COLUMNS = {"pressure": "p", "velocity_x": "u", "velocity_z": "w"}
_PLATE_COLUMNS = ("force_z", "pressure_above", "pressure_below")


@dataclass(frozen=True)
class Output:
    """A run's output directory: its scene, kernel, solids and snapshot list."""

    directory: Path
    scene: Scene
    kernel: Kernel
    flume: Flume  # the solids as the run built them
    solids: Solids
    grid: CellGrid  # the run's cell grid
    entries: list[tuple[float, Path]]  # (time, VTU path), in time order

    @property
    def times(self) -> np.ndarray:
        return np.array([t for t, _ in self.entries])

    def snapshot(self, index: int) -> Snapshot:
        """The snapshot entries[index], read from its VTU file."""
        path = self.entries[index][1]
        try:
            return read_vtu(path)
        except (OSError, meshio.ReadError) as err:
            raise SceneError(f"{path}: cannot read snapshot ({err})") from None

    def nearest(self, time: float | None) -> int:
        """Index of the snapshot nearest `time` (the latest for None)."""
        if time is None:
            return len(self.entries) - 1
        return int(np.argmin(np.abs(self.times - time)))


def load_output(outdir: str | Path) -> Output:
    """Open an output directory (SceneError if it is not one). The flume is rebuilt as the
    run built it (build.build_solver), without building the solver."""
    outdir = Path(outdir)
    pvd, resolved = outdir / "particles.pvd", outdir / "scene.resolved.toml"
    if not outdir.is_dir():
        raise SceneError(f"{outdir}: no such output directory")
    for path in (pvd, resolved):
        if not path.is_file():
            raise SceneError(f"{outdir}: no {path.name} (not a sphwave output directory?)")
    scene = load_scene(resolved)
    entries = read_pvd(pvd)
    if not entries:
        raise SceneError(f"{pvd}: lists no snapshots")
    particles, flume, _ = build_geometry(scene)
    res = scene.resolution
    kernel = make_kernel(scene.physics.kernel, res.coefh * res.dp)
    return Output(outdir, scene, kernel, flume, solids_of(flume, scene.fluid.rho0),
                  flume_grid(particles.pos, flume, kernel.h), entries)


def cloud_for(output: Output, snapshot: Snapshot) -> Cloud:
    """A snapshot sorted into the run's cell grid, for the probes; SceneError if it was
    written with another kernel than the scene's (a scene.resolved.toml edited after the
    run)."""
    fd, k = snapshot.field_data, output.kernel
    h, kind = fd.get("smoothing_length", k.h), fd.get("kernel", float(k.kind))
    if not math.isclose(h, k.h, rel_tol=1e-9) or int(kind) != k.kind:
        raise SceneError(f"snapshot at t = {snapshot.time:g} s has kernel {int(kind)}, h = {h:g};"
                         f" the scene gives kernel {k.kind}, h = {k.h:g}")
    return Cloud.of_arrays(snapshot.pos, snapshot.rho, snapshot.mass, snapshot.kind,
                           output.grid)


def _refuse_inside_solids(fl, xs: np.ndarray, pts: np.ndarray) -> None:
    """A surface gauge must lie between the piston's furthest face and the end wall, and a
    point probe in front of every solid surface (the piston taken at its furthest)."""
    lo = fl.piston.stroke
    for x in xs:
        if not lo < x < fl.length:
            raise SceneError(f"--x {x:g}: inside a solid; a surface gauge must lie between "
                             f"the piston's furthest face ({lo:.4g} m) and the end wall "
                             f"({fl.length:g} m)")
    if len(pts):
        depth = fl.penetrations(pts, lo)
        for (px, pz), behind in zip(pts, depth.T, strict=True):
            if behind.max() > 0.0:
                name = fl.boundaries[int(np.argmax(behind))].name
                raise SceneError(f"--point {px:g} {pz:g}: {behind.max():.3g} m behind the "
                                 f"{name}'s surface; a probe must lie in the fluid's space")


def extract_gauges(outdir: str | Path, x: Sequence[float],
                   points: Sequence[tuple[float, float]] = (),
                   plate: bool = False, sensors: Sequence[tuple[float, float]] = (),
                   sensor_size: float = 0.0, runup: bool = False) -> dict[str, np.ndarray]:
    """Gauges at every snapshot: time (n_t,), x (n_x,), eta (n_t, n_x) = surface - depth
    by the kernel sum, eta_volume (n_t, n_x) by the water's volume (probes.py);
    with points ((x, z) pairs) also points (n_p, 2) and the interpolated pressure,
    velocity_x and velocity_z (n_t, n_p); with `plate`, the plate's force_z and the
    pressures above and below it at its middle (n_t,), as the run's /plate records them.
    With `sensors` ((x, z) on solid faces) the pressure sensors' centres on their faces,
    sensors (n_s, 2), and their readings, sensor_pressure (n_t, n_s), each averaged over
    `sensor_size` along its face as the run's /probes records them (sensors.py). With
    `runup`, the faces' names, faces (n_f,), and the water's level on each above the still
    level, runup (n_t, n_f), with where it touches, runup_x, and the contact reading
    likewise, contact and contact_x, as the run's /runup (runup.py). Units in UNITS."""
    out = load_output(outdir)
    fl, kern = out.flume, out.kernel
    if plate and fl.plate is None:
        raise SceneError(f"{outdir}: the scene has no [plate] for the plate force")
    xs = np.asarray(x, dtype=np.float64).reshape(-1)
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    _refuse_inside_solids(fl, xs, pts)
    placed = place_sensors(fl, sensors, sensor_size, key="--sensor") if len(sensors) else []
    n_t, n_p = len(out.entries), len(pts)
    result = {"time": out.times, "x": xs, "eta": np.empty((n_t, xs.size)),
              "eta_volume": np.empty((n_t, xs.size))}
    if n_p:
        result["points"] = pts
        result |= {key: np.empty((n_t, n_p)) for key in _POINT_COLUMNS}
    if placed:
        result["sensors"] = np.array([s.centre for s in placed])
        result["sensor_pressure"] = np.empty((n_t, len(placed)))
    if runup:
        result["faces"] = np.array([f.name for f in fl.runup_faces()])
        result["runup"] = np.empty((n_t, len(result["faces"])))
        for key in ("runup_x", "contact", "contact_x"):
            result[key] = np.empty((n_t, len(result["faces"])))
    if plate:
        result |= {key: np.empty(n_t) for key in _PLATE_COLUMNS}
        middle = out.scene.plate.start + 0.5 * out.scene.plate.length
    for i in range(n_t):
        snap = out.snapshot(i)
        cloud = cloud_for(out, snap)
        result["eta"][i] = [free_surface(cloud, kern, out.solids.plate, float(xi),
                                         fl.floor(float(xi))) - fl.depth for xi in xs]
        piston_x = fl.piston.position(float(out.times[i]))
        result["eta_volume"][i] = [volume_surface(cloud, fl, float(xi), piston_x) - fl.depth
                                   for xi in xs]
        if n_p:
            for key, values in (("pressure", snap.pressure), ("velocity_x", snap.vel[:, 0]),
                                ("velocity_z", snap.vel[:, 1])):
                result[key][i] = field(cloud, kern, out.solids.plate, values, pts[:, 0],
                                       pts[:, 1])
        if runup:
            fluid = snap.pos[snap.kind == FLUID]
            r = face_readings(fluid, fl.runup_faces(piston_x), fl.dp)
            result["runup"][i], result["runup_x"][i] = r.z - fl.depth, r.x
            result["contact"][i], result["contact_x"][i] = r.contact_z - fl.depth, r.contact_x
        if placed:
            result["sensor_pressure"][i] = sensor_pressures(
                cloud, kern, out.solids.plate, snap.pressure, placed)
        if plate:
            values = plate_pressures(cloud, kern, fl.plate, snap.pressure, middle)
            for key, value in zip(_PLATE_COLUMNS, values, strict=True):
                result[key][i] = value
    return result


def gauge_columns(result: dict[str, np.ndarray]) -> tuple[list[str], np.ndarray]:
    """CSV column names (time, eta_x6, p_x10_z0.1, u_..., w_...) and the (n_t, n) table."""
    names = ["time", *(f"eta_x{xi:g}" for xi in result["x"]),
             *(f"eta_volume_x{xi:g}" for xi in result["x"])]
    cols = [result["time"][:, None], result["eta"], result["eta_volume"]]
    for key, short in _POINT_COLUMNS.items():
        if key in result:
            names += [f"{short}_x{px:g}_z{pz:g}" for px, pz in result["points"]]
            cols.append(result[key])
    if "sensors" in result:
        names += [f"sensor_x{px:g}_z{pz:g}" for px, pz in result["sensors"]]
        cols.append(result["sensor_pressure"])
    for key in _PLATE_COLUMNS:
        if key in result:
            names.append(f"plate_{key}")
            cols.append(result[key][:, None])
    if "faces" in result:
        short = [str(f).replace(" ", "_") for f in result["faces"]]
        for key in ("runup", "runup_x", "contact", "contact_x"):
            names += [f"{key}_{f}" for f in short]
            cols.append(result[key])
    return names, np.hstack(cols)


def write_gauges(result: dict[str, np.ndarray], path: str | Path) -> Path:
    """Write `result` (extract_gauges) as .csv (one row per time) or .h5 (one dataset per
    key, with a units attribute), chosen by the suffix."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".csv", ".h5", ".hdf5"):
        raise ValueError(f"{path}: unknown gauge file type {path.suffix!r}; use .csv or .h5")
    path.parent.mkdir(parents=True, exist_ok=True)
    if suffix == ".csv":
        names, table = gauge_columns(result)
        with path.open("w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(names)
            writer.writerows([[f"{v:.12g}" for v in row] for row in table])
        return path
    with h5py.File(path, "w") as f:
        for key, value in result.items():
            if value.dtype.kind == "U":  # names (h5py stores bytes)
                value = value.astype("S")
            f.create_dataset(key, data=value).attrs["units"] = UNITS.get(key, "")
    return path
