"""A run that goes bad stops with a clear message and leaves its last good state."""

import h5py
import numpy as np
import pytest

from sphwave.build import build_geometry
from sphwave.callbacks import InstabilityError
from sphwave.io.vtu import read_pvd, read_vtu
from sphwave.run import make_simulation
from sphwave.scene import scene_from_dict


def test_absurd_time_step_is_caught(tmp_path):
    scene = scene_from_dict({"domain": {"length": 1.0}, "resolution": {"dp": 0.04},
                             "wavemaker": {"height": 0.03}, "time": {"end": 5.0},
                             "output": {"interval": 0.5}})
    sim = make_simulation(scene, tmp_path, progress=False)
    stable = sim.solver.stable_dt
    sim.solver.stable_dt = lambda: 40.0 * stable()  # 40 x the CFL limit
    with pytest.raises(InstabilityError) as err:
        sim.run()
    msg = str(err.value)
    assert "at step" in msg and "t = " in msg and "particle id" in msg
    assert "last_good_state.vtu" in msg
    snap = read_vtu(tmp_path / "last_good_state.vtu")
    assert snap.time < sim.t and snap.pos.shape[0] == sim.solver.particles.n
    # nothing already written is lost: the series and every snapshot the PVD lists open in
    # their readers and reach the last output time before the stop
    with h5py.File(tmp_path / "timeseries.h5") as h5:
        t = h5["diagnostics/time"][:]
    assert len(t) > 1 and t[-1] <= sim.t
    entries = read_pvd(tmp_path / "particles.pvd")
    assert [read_vtu(path).time for _, path in entries] == pytest.approx(
        0.5 * np.arange(len(entries)), abs=1e-9)
    assert entries[-1][0] <= sim.t < entries[-1][0] + 0.5


def test_cli_reports_instability(tmp_path, capsys, monkeypatch):
    from sphwave import cli
    from sphwave.solver import Solver

    original = Solver.stable_dt
    monkeypatch.setattr(Solver, "stable_dt", lambda self: 40.0 * original(self))
    case = tmp_path / "c.toml"
    case.write_text('[domain]\nlength = 1.0\n[resolution]\ndp = 0.04\n[wavemaker]\n'
                    'height = 0.03\n[time]\nend = 5.0\n')
    assert cli.main(["run", str(case), "-o", str(tmp_path / "o"), "-q"]) == 3
    assert "run stopped" in capsys.readouterr().err


def test_penetration_is_the_depth_behind_the_nearest_solid_surface():
    """Points placed by hand: behind the bed, the piston's face, the end wall, and inside the
    plate near each kind of its faces; fluid-side points read 0."""
    scene = scene_from_dict({"domain": {"length": 2.0}, "resolution": {"dp": 0.02},
                             "plate": {"position": "B", "start": 1.0, "length": 0.4}})
    flume = build_geometry(scene)[1]
    bottom, top = flume.plate.faces
    x0, x1 = flume.plate.box[:2]
    end = x1 + 0.01  # the plate's end face, dp/2 beyond its last column
    points = {(0.5, -0.02 / 3): 0.02 / 3, (0.1 - 0.004, 0.1): 0.004, (2.003, 0.1): 0.003,
              (1.2, top - 0.003): 0.003, (1.2, bottom + 0.002): 0.002,
              (end - 0.001, 0.5 * (top + bottom)): 0.001, (0.5, 0.01): 0.0,
              (1.2, top + 0.01): 0.0, (end + 0.001, bottom): 0.0}
    depth = flume.penetration(np.array(list(points)), piston_x=0.1)
    np.testing.assert_allclose(depth, list(points.values()), rtol=0, atol=1e-15)


def test_escaped_flags_deep_and_non_finite_points_with_or_without_a_bad_row():
    """Flume.penetration_and_escaped: the all-finite path (the watchdog's every 10 steps)
    and the path with a non-finite row give each finite point its depth and flag it when
    it is more than ESCAPE_DEPTH spacings deep; a non-finite point reads nan and is flagged."""
    scene = scene_from_dict({"domain": {"length": 2.0}, "resolution": {"dp": 0.02}})
    flume = build_geometry(scene)[1]
    limit = flume.ESCAPE_DEPTH * flume.dp
    pts = np.array([[0.5, 0.01], [0.5, -0.99 * limit], [0.5, -1.01 * limit],
                    [2.0 + 2 * limit, 0.1]])  # the fluid, the bed twice, the end wall
    want_depth = np.array([0.0, 0.99 * limit, 1.01 * limit, 2 * limit])
    want_deep = np.array([False, False, True, True])
    depth, deep = flume.penetration_and_escaped(pts)
    np.testing.assert_allclose(depth, want_depth, rtol=1e-12, atol=1e-15)
    assert deep.tolist() == want_deep.tolist()
    bad = np.vstack([pts, [[np.nan, 0.1]]])
    depth, deep = flume.penetration_and_escaped(bad)
    np.testing.assert_allclose(depth[:-1], want_depth, rtol=1e-12, atol=1e-15)
    assert np.isnan(depth[-1]) and deep.tolist() == [*want_deep.tolist(), True]


def _lowest_fluid_at(sim, z):
    """Moves the lowest fluid particle to height z; returns its id."""
    p = sim.solver.particles
    lowest = np.flatnonzero(p.kind == 0)[np.argmin(p.pos[p.kind == 0, 1])]
    p.pos[lowest, 1] = z
    return int(p.pid[lowest])


def _tiny_run(tmp_path):
    scene = scene_from_dict({"domain": {"length": 1.0}, "resolution": {"dp": 0.04},
                             "time": {"end": 0.02}, "output": {"vtu": False}})
    return make_simulation(scene, tmp_path, progress=False)


def test_diagnostics_record_the_deepest_penetration(tmp_path):
    """A fifth of a spacing below the bed: inside the watchdog's allowance (a quarter), so the
    run goes on, and the diagnostic reads the depth."""
    sim = _tiny_run(tmp_path)
    _lowest_fluid_at(sim, -0.04 / 5)
    sim.run()
    with h5py.File(tmp_path / "timeseries.h5") as h5:
        depth = h5["diagnostics/max_penetration"]
        assert depth.attrs["units"] == "m"
        assert depth[0] == pytest.approx(0.04 / 5, abs=1e-15)
        assert h5["diagnostics/escaped"][0] == 0


def test_watchdog_stops_a_particle_a_third_of_a_spacing_inside_the_bed(tmp_path):
    sim = _tiny_run(tmp_path)
    pid = _lowest_fluid_at(sim, -0.04 / 3)
    with pytest.raises(InstabilityError) as err:
        sim.run()
    msg = str(err.value)
    assert f"id {pid}, is 13.3 mm (0.33 dp) behind the bed's surface" in msg, msg
    assert "allowed: 0.25 dp = 10 mm" in msg and "at step 0" in msg


def test_watchdog_names_the_solid_a_particle_is_in(tmp_path):
    """Behind the end wall's face by 0.3 dp, and inside the plate through its top face."""
    scene = scene_from_dict({"domain": {"length": 1.0}, "resolution": {"dp": 0.02},
                             "plate": {"position": "B", "start": 0.4, "length": 0.2},
                             "time": {"end": 0.01}, "output": {"vtu": False}})
    for where, (x, z), name in (("wall", (1.0 + 0.006, 0.05), "end wall"),
                                ("plate", (0.5, 0.1 - 0.007), "plate")):
        sim = make_simulation(scene, tmp_path / where, progress=False)
        p = sim.solver.particles
        i = np.flatnonzero(p.kind == 0)[0]
        p.pos[i] = x, z
        with pytest.raises(InstabilityError, match=f"behind the {name}'s surface"):
            sim.run()


@pytest.mark.parametrize("array, row, value", [("vel", 1, np.nan), ("pos", 0, np.inf),
                                               ("rho", None, -np.inf)])
def test_one_non_finite_value_anywhere_trips_the_check_and_names_its_particle(
        tmp_path, array, row, value):
    """The check's one pass (watchdog._all_finite) against a single bad entry in the arrays'
    last row, the last one the pass reaches (any kind: a wall at NaN is as bad)."""
    sim = _tiny_run(tmp_path)
    s = sim.solver
    assert sim.callbacks["watchdog"].problems(s)[0] == ""
    p = s.particles
    i = p.n - 1
    getattr(p, array)[(i, row) if row is not None else i] = value
    what, bad = sim.callbacks["watchdog"].problems(s)
    assert what == "non-finite position, velocity or density"
    assert np.flatnonzero(bad).tolist() == [i]


@pytest.mark.parametrize("factor, trips", [(1.301, True), (0.699, True), (1.299, False),
                                           (0.701, False)])
def test_the_density_band_is_rho0_1_plus_minus_0_3_for_the_fluid_only(tmp_path, factor, trips):
    """A fluid particle just outside the band trips it, just inside does not; a wall particle
    far outside it (walls are not checked) never does."""
    sim = _tiny_run(tmp_path)
    s = sim.solver
    p = s.particles
    wall = np.flatnonzero(p.kind != 0)[0]
    p.rho[wall] = 2.0 * s.eos.rho0
    assert sim.callbacks["watchdog"].problems(s)[0] == ""
    i = np.flatnonzero(p.kind == 0)[-1]
    p.rho[i] = factor * s.eos.rho0
    what, bad = sim.callbacks["watchdog"].problems(s)
    assert what.startswith("density outside rho0 (1 +- 0.3)") == trips
    assert np.flatnonzero(bad).tolist() == ([i] if trips else [])
