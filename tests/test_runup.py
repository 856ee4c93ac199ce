"""Run-up (sphwave/runup.py): the highest water touching each solid face, on still lattices,
prescribed sheets and random clouds against a brute-force reading written here; the run's
/runup against the same reading of its VTU files."""

import math

import h5py
import meshio
import numpy as np
import pytest

from sphwave.build import build_geometry
from sphwave.cli import main
from sphwave.particles import FLUID
from sphwave.runup import Face, face_levels
from sphwave.scene import load_scene, scene_from_dict

DP = 0.01


def reference_levels(pos, faces, dp):
    """Plain loops: for every particle and every segment the distance to the segment and
    the side it lies on (the cross product with the segment's direction); the level of the
    highest particle within dp on the fluid's side, z + dp/2, capped by the face's top."""
    out = []
    for face in faces:
        best = math.nan
        for px, pz in pos:
            touches = False
            for (ax, az), (bx, bz) in zip(face.points[:-1], face.points[1:], strict=True):
                ex, ez = bx - ax, bz - az
                t = min(max(((px - ax) * ex + (pz - az) * ez) / (ex * ex + ez * ez), 0.0), 1.0)
                dist = math.hypot(px - ax - t * ex, pz - az - t * ez)
                if dist < dp and ex * (pz - az) - ez * (px - ax) > 0.0:
                    touches = True
            if touches:
                level = min(pz + 0.5 * dp, max(face.points[:, 1]))
                best = level if math.isnan(best) else max(best, level)
        out.append(best)
    return np.array(out)


@pytest.mark.parametrize("case", ["cases/solitary_flume_short.toml", "cases/solitary_beach.toml",
                                  "cases/solitary_plate.toml", "cases/solitary_wall.toml"])
def test_still_lattice_reads_the_still_level_on_every_wet_face(case):
    """At t = 0 the top row stands dp/2 under the still level h: every face that reaches the
    surface reads h to round-off (a submerged plate's faces their own top), a dry one NaN,
    and on the beach x is the still shoreline."""
    scene = load_scene(case)
    particles, flume, _ = build_geometry(scene)
    faces = flume.runup_faces()
    z, x = face_levels(particles.pos[particles.kind == FLUID], faces, flume.dp)
    h = flume.depth
    for face, zi, xi in zip(faces, z, x, strict=True):
        top = face.points[:, 1].max()
        if face.name.startswith("plate"):
            assert zi == pytest.approx(min(top, h), abs=1e-12)
        elif face.name == "end wall" and flume.bed.height(np.array([flume.length]))[0] > h:
            assert math.isnan(zi)  # the beach rises above the water before the wall
        else:
            assert zi == pytest.approx(h, abs=1e-12), face.name
        if face.name == "sloping bed":
            profile = np.asarray(scene.bed.profile)
            shore = np.interp(h, profile[1:, 1], profile[1:, 0])
            assert xi == pytest.approx(shore, abs=1e-9)


SLOPE = Face("slope", np.array([[0.0, 0.0], [1.0, 0.0], [3.0, 0.1]]))  # 1:20 from x = 1 m
WALL = Face("wall", np.array([[2.0, 0.0], [2.0, 0.3]]))


def sheet_on_slope(z_top, layers):
    """A sheet `layers` particles thick on the 1:20 slope, its particles dp/2 + j dp above
    the slope along the normal, from x = 1.2 m up to where the cells' tops reach z_top."""
    n = np.array([-0.05, 1.0]) / math.hypot(0.05, 1.0)
    tangent = np.array([1.0, 0.05]) / math.hypot(0.05, 1.0)
    pts = []
    for j in range(layers):
        s = 0.2 * math.hypot(1.0, 0.05)
        while True:
            p = np.array([1.0, 0.0]) + s * tangent + (0.5 + j) * DP * n
            if p[1] + 0.5 * DP > z_top + 1e-12:
                break
            pts.append(p)
            s += DP
    pts = np.array(pts)
    return pts, pts[:, 1].max() + 0.5 * DP


@pytest.mark.parametrize("layers", [1, 2, 3])
def test_a_sheet_on_a_slope_reads_its_top_whatever_its_thickness(layers):
    pos, top = sheet_on_slope(0.06, layers)
    z, x = face_levels(pos, [SLOPE], DP)
    assert z[0] == pytest.approx(top, abs=1e-12)
    assert x[0] == pytest.approx(1.0 + 20.0 * top, abs=1e-9)  # where the slope reaches it


def test_a_sheet_on_a_wall_reads_its_top_and_nothing_off_or_behind_the_face_counts():
    column = np.array([[2.0 - 0.5 * DP, 0.005 + DP * k] for k in range(15)])
    z, _ = face_levels(column, [WALL], DP)
    assert z[0] == pytest.approx(column[-1, 1] + 0.5 * DP, abs=1e-12)
    # a higher particle just beyond one spacing off the face, or behind it, is not touching
    off = np.vstack([column, [[2.0 - 1.001 * DP, 0.25]], [[2.0 + 0.5 * DP, 0.28]]])
    z_off, _ = face_levels(off, [WALL], DP)
    assert z_off[0] == z[0]
    # the same particle at 0.999 dp touches
    near = np.vstack([column, [[2.0 - 0.999 * DP, 0.25]]])
    assert face_levels(near, [WALL], DP)[0][0] == pytest.approx(0.25 + 0.5 * DP, abs=1e-12)
    # nothing near: NaN
    assert math.isnan(face_levels(column + [-0.1, 0.0], [WALL], DP)[0][0])


def test_random_clouds_agree_with_the_brute_force_reading():
    rng = np.random.default_rng(7)
    faces = [SLOPE, WALL, Face("lid", np.array([[0.5, 0.05], [1.5, 0.05]]))]
    for _ in range(20):
        pos = rng.uniform([0.0, -0.01], [2.1, 0.2], size=(300, 2))
        z, _ = face_levels(pos, faces, DP)
        np.testing.assert_allclose(z, reference_levels(pos, faces, DP), rtol=0, atol=1e-15)


def test_the_runs_runup_is_the_reading_of_its_vtu_files(tmp_path):
    """A wave climbing the end wall of a 1 m flume at 10 ppd: /runup of timeseries.h5 at
    each snapshot's time equals the brute-force reading of that VTU file's fluid
    particles, and `sphwave gauges --runup` writes the same from the files."""
    out = tmp_path / "wall"
    scene = {"name": "wall", "domain": {"length": 1.0, "depth": 0.1, "height": 0.2},
             "resolution": {"dp": DP}, "wavemaker": {"kind": "impulsive", "speed": 0.3,
                                                      "duration": 0.4},
             "physics": {"wall_surface": "ghost"}, "time": {"end": 1.5},
             "gauges": {"x": [0.5], "interval": 0.05}, "output": {"interval": 0.05}}
    path = tmp_path / "wall.toml"
    import tomli_w
    path.write_text(tomli_w.dumps(scene))
    assert main(["run", str(path), "-o", str(out), "--quiet"]) == 0
    with h5py.File(out / "timeseries.h5") as f:
        names = [n.decode() for n in f["runup/faces"][:]]
        t, z = f["runup/time"][:], f["runup/z"][:]
    _, flume, _ = build_geometry(scene_from_dict(scene))
    wall = names.index("end wall")
    assert np.nanmax(z[:, wall]) > 0.1 + 2 * DP  # the water climbed two spacings or more
    checked = 0
    for vtu in sorted(out.glob("particles_*.vtu")):
        mesh = meshio.read(vtu)
        time = float(mesh.field_data["time"][0])
        fluid = mesh.point_data["kind"] == FLUID
        pos = mesh.points[fluid][:, [0, 2]]
        faces = flume.runup_faces(flume.piston.position(time))
        row = int(np.argmin(abs(t - time)))
        assert abs(t[row] - time) < 1e-9
        np.testing.assert_allclose(z[row], reference_levels(pos, faces, DP), atol=1e-12)
        checked += 1
    assert checked >= 20
    csv = tmp_path / "runup.csv"
    assert main(["gauges", str(out), "--runup", "-o", str(csv)]) == 0
    table = np.genfromtxt(csv, delimiter=",", names=True)
    assert np.nanmax(table["runup_end_wall"]) == pytest.approx(np.nanmax(z[:, wall]) - 0.1,
                                                              abs=1e-12)
