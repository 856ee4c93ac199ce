"""Run-up (sphwave/runup.py): the highest water touching each solid face and where it meets
the face (the contact reading), on still lattices, prescribed sheets and random clouds
against brute-force readings written here; the run's /runup against the same readings of
its VTU files, at a wall and on a beach."""

import math

import h5py
import meshio
import numpy as np
import pytest

from sphwave.build import build_geometry
from sphwave.cli import main
from sphwave.particles import FLUID
from sphwave.runup import Face, face_readings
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


SAMPLES = 500  # per spacing along a face: the brute-force contact's sampling step dp / 500


def _height_at(pts, lengths, s):
    """The polyline's height at arc length s (clipped to its ends), segment by segment."""
    s = min(max(s, 0.0), sum(lengths))
    for (_ax, az), (_bx, bz), length in zip(pts[:-1], pts[1:], lengths, strict=True):
        if s <= length:
            return az + (bz - az) * s / length
        s -= length
    return pts[-1][1]


def reference_contacts(pos, faces, dp):
    """Plain loops: each touching particle's nearest point on the face (its foot, by every
    segment in turn, as arc length), then the face sampled every dp / SAMPLES within dp/2 of
    each foot; the contact is the highest sample. Sampling misses the true maximum by at
    most the step (a face rises at most 1 per unit length)."""
    out = []
    for face in faces:
        pts = face.points
        lengths = [math.dist(a, b) for a, b in zip(pts[:-1], pts[1:], strict=True)]
        top = math.nan
        for px, pz in pos:
            best, start = None, 0.0
            for (ax, az), (bx, bz), length in zip(pts[:-1], pts[1:], lengths, strict=True):
                ex, ez = bx - ax, bz - az
                t = min(max(((px - ax) * ex + (pz - az) * ez) / (ex * ex + ez * ez), 0.0), 1.0)
                dist = math.hypot(px - ax - t * ex, pz - az - t * ez)
                if best is None or dist < best[0]:
                    best = (dist, ex * (pz - az) - ez * (px - ax) > 0.0, start + t * length)
                start += length
            if best[0] < dp and best[1]:
                for j in range(SAMPLES + 1):
                    z = _height_at(pts, lengths, best[2] - 0.5 * dp + j * dp / SAMPLES)
                    top = z if math.isnan(top) else max(top, z)
        out.append(top)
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
    r = face_readings(particles.pos[particles.kind == FLUID], faces, flume.dp)
    z, x = r.z, r.x
    h = flume.depth
    for face, zi, xi, ci in zip(faces, z, x, r.contact_z, strict=True):
        if face.name == "sloping bed":
            # the last top-row particle (at h - dp/2) touches the slope at most dp off it,
            # so its foot, and the contact, stand between h - dp/2 - dp and h - dp/2 + dp/2
            assert h - 1.5 * flume.dp < ci <= h
        elif not math.isnan(zi) and not face.name.startswith("plate"):
            assert ci == pytest.approx(zi, abs=1e-12), face.name  # a vertical face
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
    r = face_readings(pos, [SLOPE], DP)
    assert r.z[0] == pytest.approx(top, abs=1e-12)
    assert r.x[0] == pytest.approx(1.0 + 20.0 * top, abs=1e-9)  # where the slope reaches it
    # the contact: the bottom layer reaches furthest; its last particle's foot is s along
    # the slope from (1, 0), and the water's cell reaches dp/2 beyond it
    hyp = math.hypot(1.0, 0.05)
    tangent = np.array([1.0, 0.05]) / hyp
    s_last = max((p - [1.0, 0.0]) @ tangent for p in pos)
    assert r.contact_z[0] == pytest.approx((s_last + 0.5 * DP) * 0.05 / hyp, abs=1e-12)
    assert r.contact_x[0] == pytest.approx(1.0 + (s_last + 0.5 * DP) / hyp, abs=1e-12)
    # each layer ends where its cells' tops reach z_top, so the edge is the bottom layer's
    # last particle: the water's top stands at least that cell's height over its foot,
    # dp/2 (1 + cos b) - dp/2 sin b (the foot dp/2 further along), above the contact
    cos_b, sin_b = 1.0 / hyp, 0.05 / hyp
    assert top - r.contact_z[0] >= 0.5 * DP * (1.0 + cos_b - sin_b) - 1e-12


def test_a_sheet_on_a_wall_reads_its_top_and_nothing_off_or_behind_the_face_counts():
    column = np.array([[2.0 - 0.5 * DP, 0.005 + DP * k] for k in range(15)])
    z = face_readings(column, [WALL], DP).z
    assert z[0] == pytest.approx(column[-1, 1] + 0.5 * DP, abs=1e-12)
    # a higher particle just beyond one spacing off the face, or behind it, is not touching
    off = np.vstack([column, [[2.0 - 1.001 * DP, 0.25]], [[2.0 + 0.5 * DP, 0.28]]])
    z_off = face_readings(off, [WALL], DP).z
    assert z_off[0] == z[0]
    # the same particle at 0.999 dp touches
    near = np.vstack([column, [[2.0 - 0.999 * DP, 0.25]]])
    assert face_readings(near, [WALL], DP)[0][0] == pytest.approx(0.25 + 0.5 * DP, abs=1e-12)
    # nothing near: NaN
    assert math.isnan(face_readings(column + [-0.1, 0.0], [WALL], DP)[0][0])


def test_random_clouds_agree_with_the_brute_force_reading():
    rng = np.random.default_rng(7)
    faces = [SLOPE, WALL, Face("lid", np.array([[0.5, 0.05], [1.5, 0.05]]))]
    for _ in range(20):
        pos = rng.uniform([0.0, -0.01], [2.1, 0.2], size=(300, 2))
        r = face_readings(pos, faces, DP)
        np.testing.assert_allclose(r.z, reference_levels(pos, faces, DP), rtol=0, atol=1e-15)
        # the brute force samples every dp / SAMPLES: it can fall short by that much
        ref = reference_contacts(pos, faces, DP)
        assert np.all((r.contact_z >= ref - 1e-12) & (r.contact_z <= ref + DP / SAMPLES)
                      | (np.isnan(ref) & np.isnan(r.contact_z)))


WALL_RUN = {"name": "wall", "domain": {"length": 1.0, "depth": 0.1, "height": 0.2},
            "wavemaker": {"kind": "impulsive", "speed": 0.3, "duration": 0.4}}
# a 1:5 beach from x = 0.4 m (the still shoreline at 0.9 m), with the wall force the beach
# case names (without it a particle goes into a stair: docs/notebook.md, 2026-12-19)
BEACH_RUN = {"name": "beach", "domain": {"length": 1.2, "depth": 0.1, "height": 0.2},
             "bed": {"profile": [[0.0, 0.0], [0.4, 0.0], [1.2, 0.16]]},
             "wavemaker": {"kind": "impulsive", "speed": 0.3, "duration": 0.4},
             "physics": {"wall_repulsion": "lennard_jones"}}


@pytest.mark.parametrize("base, face_name", [(WALL_RUN, "end wall"),
                                              (BEACH_RUN, "sloping bed")])
def test_the_runs_runup_is_the_reading_of_its_vtu_files(tmp_path, base, face_name):
    """A wave climbing the end wall of a 1 m flume, or a 1:5 beach, at 10 ppd: /runup of
    timeseries.h5 (both readings) at each snapshot's time equals the brute-force readings
    of that VTU file's fluid particles, and `sphwave gauges --runup` writes the same from
    the files."""
    out = tmp_path / "run"
    scene = {**base, "resolution": {"dp": DP},
             "physics": {**base.get("physics", {}), "wall_surface": "ghost"},
             "time": {"end": 1.5}, "gauges": {"x": [0.3], "interval": 0.05},
             "output": {"interval": 0.05}}
    path = tmp_path / "scene.toml"
    import tomli_w
    path.write_text(tomli_w.dumps(scene))
    assert main(["run", str(path), "-o", str(out), "--quiet"]) == 0
    with h5py.File(out / "timeseries.h5") as f:
        names = [n.decode() for n in f["runup/faces"][:]]
        t, z, contact = f["runup/time"][:], f["runup/z"][:], f["runup/contact_z"][:]
    _, flume, _ = build_geometry(scene_from_dict(scene))
    face = names.index(face_name)
    assert np.nanmax(contact[:, face]) > 0.1 + 2 * DP  # the water climbed two spacings or more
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
        ref = reference_contacts(pos, faces, DP)  # sampled: short by at most dp / SAMPLES
        ok = (contact[row] >= ref - 1e-12) & (contact[row] <= ref + DP / SAMPLES)
        assert np.all(ok | (np.isnan(ref) & np.isnan(contact[row])))
        checked += 1
    assert checked >= 20
    csv = tmp_path / "runup.csv"
    assert main(["gauges", str(out), "--runup", "-o", str(csv)]) == 0
    table = np.genfromtxt(csv, delimiter=",", names=True)
    key = face_name.replace(" ", "_")
    assert np.nanmax(table[f"runup_{key}"]) == pytest.approx(np.nanmax(z[:, face]) - 0.1,
                                                             abs=1e-12)
    assert np.nanmax(table[f"contact_{key}"]) == pytest.approx(
        np.nanmax(contact[:, face]) - 0.1, abs=1e-12)
