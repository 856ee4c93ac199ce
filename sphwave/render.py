"""Off-screen images and movies of a run's snapshots (pyvista).

The x-z plane is seen from -y (x to the right, z up) in parallel projection: fluid
particles coloured by a field, boundary particles grey, the free surface (probes.py) as a
black line, the time as the title.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sphwave.io.vtu import Snapshot
from sphwave.particles import FLUID
from sphwave.postprocess import Output, cloud_for, load_output
from sphwave.probes import free_surface
from sphwave.scene import SceneError

FIELDS = {"pressure": ("pressure", "Pa"), "velocity": ("velocity magnitude", "m/s"),
          "density": ("density", "kg/m^3")}


def _values(snap: Snapshot, field: str) -> np.ndarray:
    if field not in FIELDS:
        raise ValueError(f"field {field!r}: must be one of {', '.join(FIELDS)}")
    if field == "velocity":
        return np.hypot(snap.vel[:, 0], snap.vel[:, 1])
    return snap.pressure if field == "pressure" else snap.rho


def _xlim(output: Output, xlim: tuple[float, float] | None) -> tuple[float, float]:
    if xlim is not None:
        x0, x1 = sorted(map(float, xlim))
        if x1 - x0 < output.flume.dp:
            raise SceneError(f"--xlim {x0:g} {x1:g}: the range must span at least the run's "
                             f"spacing dp = {output.flume.dp:g} m")
        return x0, x1
    reach = output.flume.layers * output.flume.dp
    return -reach, output.flume.length + reach


def _frame(output: Output, snap: Snapshot, field: str, window_size: tuple[int, int],
           xlim: tuple[float, float] | None, clim: tuple[float, float] | None) -> np.ndarray:
    """The rendered image (rows, columns, RGB) of one snapshot."""
    import pyvista

    pyvista.OFF_SCREEN = True
    fl = output.flume
    x0, x1 = _xlim(output, xlim)
    values = _values(snap, field)
    x, z = snap.pos[:, 0], snap.pos[:, 1]
    keep = (x >= x0 - fl.dp) & (x <= x1 + fl.dp) & fl.drawn(snap.pos, snap.kind)
    fluid, solid = keep & (snap.kind == FLUID), keep & (snap.kind != FLUID)

    def cloud(mask: np.ndarray, y: float) -> pyvista.PolyData:
        return pyvista.PolyData(np.column_stack([x[mask], np.full(mask.sum(), y), z[mask]]))

    probe = cloud_for(output, snap)
    xs = np.arange(max(x0, 0.5 * fl.dp), min(x1, fl.length) + 1e-9 * fl.dp, fl.dp)
    zs = np.array([free_surface(probe, output.kernel, output.solids.plate, float(xi),
                                fl.floor(float(xi))) for xi in xs])
    width, height = window_size
    z0 = -fl.layers * fl.dp
    z1 = max(fl.height, float(z[keep].max(initial=fl.height)))
    # half the view height: the whole x range in 95 % of the width, z in 70 % of the height
    scale = max(0.5 * (x1 - x0) * height / (0.95 * width), 0.5 * (z1 - z0) / 0.7)
    point_size = float(np.clip(0.9 * fl.dp * height / (2.0 * scale), 1.0, 50.0))
    plotter = pyvista.Plotter(off_screen=True, window_size=list(window_size))
    try:
        plotter.set_background("white")
        if fluid.any():  # y < 0 is nearer the camera: fluid over solids, the line over both
            name, unit = FIELDS[field]
            plotter.add_mesh(cloud(fluid, -0.5 * fl.dp), scalars=values[fluid], cmap="viridis",
                             clim=clim, point_size=point_size,
                             scalar_bar_args={"title": f"{name} ({unit})", "color": "black",
                                              "vertical": False, "position_x": 0.3,
                                              "position_y": 0.02, "width": 0.4,
                                              "height": 0.1, "fmt": "%.4g", "n_labels": 5})
            plotter.scalar_bar.SetTextPositionToPrecedeScalarBar()
        if solid.any():
            plotter.add_mesh(cloud(solid, 0.0), color="grey", point_size=point_size)
        if xs.size > 1:
            line = np.column_stack([xs, np.full(xs.size, -fl.dp), zs])
            plotter.add_mesh(pyvista.lines_from_points(line), color="black", line_width=2)
        plotter.add_text(f"t = {snap.time:.3f} s", position="upper_edge", font_size=12,
                         color="black")
        centre = (0.5 * (x0 + x1), 0.0, 0.5 * (z0 + z1))
        cam = plotter.camera
        cam.focal_point = centre
        cam.position = (centre[0], centre[1] - 10.0 * (x1 - x0), centre[2])
        cam.up = (0.0, 0.0, 1.0)
        plotter.enable_parallel_projection()
        cam.parallel_scale = scale
        plotter.reset_camera_clipping_range()
        return plotter.screenshot(return_img=True)
    finally:
        plotter.close()


def render_snapshot(outdir: str | Path, time: float | None = None, field: str = "pressure",
                    path: str | Path | None = None,
                    window_size: tuple[int, int] = (1600, 500),
                    xlim: tuple[float, float] | None = None,
                    clim: tuple[float, float] | None = None) -> Path:
    """PNG of the snapshot nearest `time` (the latest for None); default path
    outdir/images/<field>_t<time>.png. Returns the path written."""
    import imageio.v3 as iio

    output = load_output(outdir)
    snap = output.snapshot(output.nearest(time))
    image = _frame(output, snap, field, window_size, xlim, clim)
    path = Path(path) if path else output.directory / "images" / f"{field}_t{snap.time:.3f}.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    iio.imwrite(path, image)
    return path


def render_movie(outdir: str | Path, field: str = "pressure", path: str | Path | None = None,
                 fps: float = 10, window_size: tuple[int, int] = (1600, 500),
                 xlim: tuple[float, float] | None = None) -> Path:
    """A movie over all snapshots, one colour range for all frames: .mp4 through
    imageio-ffmpeg when that is installed, else (or for a .gif path) an animated .gif.
    Default path outdir/images/<field>.mp4. Returns the path written."""
    import imageio.v2 as imageio

    output = load_output(outdir)
    path = Path(path) if path else output.directory / "images" / f"{field}.mp4"
    if path.suffix.lower() not in (".mp4", ".gif"):
        raise SceneError(f"-o {path}: a movie must be .mp4 or .gif")
    try:
        import imageio_ffmpeg  # noqa: F401
    except ImportError:
        path = path.with_suffix(".gif")
    lo, hi = np.inf, -np.inf
    for i in range(len(output.entries)):
        snap = output.snapshot(i)
        v = _values(snap, field)[snap.kind == FLUID]
        lo, hi = min(lo, float(v.min(initial=np.inf))), max(hi, float(v.max(initial=-np.inf)))
    clim = (lo, hi) if lo < hi else None
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".mp4":
        writer = imageio.get_writer(path, fps=fps, macro_block_size=2)
    else:
        writer = imageio.get_writer(path, mode="I", duration=1000.0 / fps, loop=0)
    with writer:
        for i in range(len(output.entries)):
            frame = _frame(output, output.snapshot(i), field, window_size, xlim, clim)
            writer.append_data(frame[: frame.shape[0] // 2 * 2, : frame.shape[1] // 2 * 2])
    return path
