"""Post-processing from the files: gauges as in the run, surface and pressure probes, images."""

import csv
import math

import h5py
import imageio.v3 as iio
import numpy as np
import pytest

from sphwave.cli import main
from sphwave.kernels import make_kernel
from sphwave.postprocess import cloud_for, extract_gauges, load_output, write_gauges
from sphwave.probes import Cloud, field, free_surface
from sphwave.render import render_movie, render_snapshot
from sphwave.run import make_simulation
from sphwave.scene import SceneError, scene_from_dict

GAUGES = [0.5, 1.0, 1.5]  # the last one over the plate


@pytest.fixture(scope="module")
def outdir(tmp_path_factory):
    out = tmp_path_factory.mktemp("pp")
    scene = scene_from_dict({
        "name": "pp", "domain": {"length": 2.0}, "resolution": {"dp": 0.04},
        "wavemaker": {"height": 0.03}, "gauges": {"x": GAUGES, "interval": 0.05},
        "plate": {"position": "B", "start": 1.2, "length": 0.4, "thickness": 0.04},
        "time": {"end": 0.3}, "output": {"interval": 0.05},
    })
    make_simulation(scene, out, progress=False).run()
    return out


def test_gauges_from_files_match_the_in_run_gauges(outdir):
    g = extract_gauges(outdir, GAUGES, points=[(0.5, 0.1)])
    with h5py.File(outdir / "timeseries.h5") as f:
        t_run, eta_run = f["gauges/time"][:], f["gauges/eta"][:]
        by_volume = f["gauges/eta_volume"][:]
    rows = [np.flatnonzero(np.abs(t_run - t) < 1e-9) for t in g["time"]]
    assert len(g["time"]) == 7 and all(r.size == 1 for r in rows)
    assert g["eta"] == pytest.approx(eta_run[np.concatenate(rows)], abs=1e-9)
    assert g["eta_volume"] == pytest.approx(by_volume[np.concatenate(rows)], abs=1e-9)
    assert np.abs(by_volume[1:]).max() > 1e-4  # the wave has moved the water
    assert g["pressure"].shape == g["velocity_x"].shape == g["velocity_z"].shape == (7, 1)
    assert np.isfinite(g["pressure"]).all()


def test_plate_force_from_the_files_is_the_in_run_force(outdir):
    """The plate's force and pressures recomputed from the VTU series (the particles' ids
    and arrays as written, the run's probes and cell grid) equal the in-run /plate records
    at the snapshot times to 1e-9 relative (the issue's bar; they agree to round-off)."""
    g = extract_gauges(outdir, GAUGES, plate=True)
    with h5py.File(outdir / "timeseries.h5") as f:
        t_run = f["plate/time"][:]
        rows = [int(np.flatnonzero(np.abs(t_run - t) < 1e-9)[0]) for t in g["time"]]
        for key in ("force_z", "pressure_above", "pressure_below"):
            recorded = f[f"plate/{key}"][:][rows]
            assert np.abs(recorded).min() > 1.0  # not trivially zero
            np.testing.assert_allclose(g[key], recorded, rtol=1e-9, atol=0)


def test_plate_force_needs_a_plate(tmp_path):
    scene = scene_from_dict({"name": "flat", "domain": {"length": 1.0},
                             "resolution": {"dp": 0.04}, "time": {"end": 0.02},
                             "output": {"interval": 0.01}})
    make_simulation(scene, tmp_path, progress=False).run()
    with pytest.raises(SceneError, match="no \\[plate\\]"):
        extract_gauges(tmp_path, [0.5], plate=True)


def test_still_water_surface_at_the_depth(outdir):
    out = load_output(outdir)
    cloud = cloud_for(out, out.snapshot(out.nearest(0.0)))
    dp, depth = out.scene.resolution.dp, out.scene.domain.depth
    for x in (0.3, 0.6, 0.9, 1.0):
        assert abs(free_surface(cloud, out.kernel, None, x) - depth) < 0.1 * dp


@pytest.mark.parametrize("name, coefh", [("wendland", 2.0), ("cubic", 1.3)])
def test_surface_of_a_lattice_under_a_solitary_wave(name, coefh):
    dp, height, depth, length = 0.01, 0.05, 0.2, 2.0
    k = math.sqrt(3.0 * height / (4.0 * depth**3))

    def surface(x):
        return depth + height / np.cosh(k * (x - 0.5 * length)) ** 2

    columns = []
    for xc in dp * (0.5 + np.arange(round(length / dp))):
        zs = surface(xc) - 0.5 * dp - dp * np.arange(round(surface(xc) / dp))
        columns.append(np.column_stack([np.full(zs.size, xc), zs]))
    pos = np.concatenate(columns)
    rho = np.full(len(pos), 1000.0)
    kern = make_kernel(name, coefh * dp)
    cloud = Cloud.around(pos, rho, rho * dp * dp, np.zeros(len(pos), np.int8), kern.h)
    xs = np.arange(0.1, length - 0.1, 0.25 * dp)
    err = np.array([free_surface(cloud, kern, None, x) for x in xs]) - surface(xs)
    assert np.abs(err).max() < 0.1 * dp


def test_hydrostatic_pressure_from_the_first_snapshot(outdir):
    out = load_output(outdir)
    snap = out.snapshot(0)
    dp, depth = out.scene.resolution.dp, out.scene.domain.depth
    x, z = np.meshgrid(np.linspace(0.2, 1.0, 9), np.arange(dp, depth - 3 * dp + 1e-9, 0.5 * dp))
    p = field(cloud_for(out, snap), out.kernel, out.solids.plate, snap.pressure, x, z)
    exact = out.scene.fluid.rho0 * out.scene.fluid.gravity * (depth - z)
    assert np.abs(p / exact - 1.0).max() < 0.02


def test_gauge_files(outdir, tmp_path):
    g = extract_gauges(outdir, [0.5, 1.0], points=[(0.5, 0.1), (1.4, 0.15)])
    with open(write_gauges(g, tmp_path / "g.csv"), newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:6] == ["time", "eta_x0.5", "eta_x1", "eta_volume_x0.5", "eta_volume_x1",
                          "p_x0.5_z0.1"]
    assert len(rows) == 8 and len(rows[0]) == 1 + 2 * 2 + 3 * 2
    assert np.array(rows[1:], float)[:, 1:3] == pytest.approx(g["eta"], abs=1e-12)
    assert np.array(rows[1:], float)[:, 3:5] == pytest.approx(g["eta_volume"], abs=1e-12)
    with h5py.File(write_gauges(g, tmp_path / "g.h5")) as f:
        assert f["eta"].shape == (7, 2) and f["pressure"].attrs["units"] == "Pa"
        assert f["time"].attrs["units"] == "s"
    with pytest.raises(ValueError, match="csv"):
        write_gauges(g, tmp_path / "g.txt")


def test_render_snapshot_is_not_blank(outdir, tmp_path):
    image = iio.imread(render_snapshot(outdir, path=tmp_path / "p.png"))
    assert image.shape[:2] == (500, 1600)
    rgb = image[..., :3].reshape(-1, 3)
    assert len(np.unique(rgb, axis=0)) > 20
    assert (rgb != rgb[0]).any(axis=1).mean() > 0.05  # rgb[0], the corner: background
    assert render_snapshot(outdir, 0.12, "velocity", xlim=(1.0, 1.8)) == (
        outdir / "images" / "velocity_t0.100.png")
    with pytest.raises(ValueError, match="field"):
        render_snapshot(outdir, field="vorticity")


def test_render_movie(outdir, tmp_path):
    path = render_movie(outdir, "density", tmp_path / "m.gif", window_size=(400, 200))
    assert iio.imread(path).shape[:3] == (7, 200, 400)


def test_cli(outdir, tmp_path, capsys):
    assert main(["gauges", str(outdir), "--x", "0.5", "1.0", "-o", str(tmp_path / "g.csv")]) == 0
    assert "7 snapshots" in capsys.readouterr().out
    assert (tmp_path / "g.csv").read_text().startswith(
        "time,eta_x0.5,eta_x1,eta_volume_x0.5,eta_volume_x1\n")
    assert main(["gauges", str(outdir), "--x", "0.5", "--plate", "-o",
                 str(tmp_path / "p.csv")]) == 0
    header = (tmp_path / "p.csv").read_text().splitlines()[0]
    assert header == ("time,eta_x0.5,eta_volume_x0.5,plate_force_z,plate_pressure_above,"
                      "plate_pressure_below")
    assert main(["render", str(outdir), "--time", "0.1", "--field", "density",
                 "-o", str(tmp_path / "r.png")]) == 0
    rgb = iio.imread(tmp_path / "r.png")[..., :3].reshape(-1, 3)
    assert (rgb != rgb[0]).any(axis=1).mean() > 0.05  # not a blank image
    for cmd in (["gauges", str(tmp_path / "none"), "--x", "0.5"],
                ["render", str(tmp_path / "none")], ["render", str(tmp_path)]):
        assert main(cmd) == 2
        assert "sphwave: error:" in capsys.readouterr().err
    with pytest.raises(SceneError, match="particles.pvd"):
        load_output(tmp_path)
