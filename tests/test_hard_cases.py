"""Hard cases stay numerically stable (short versions here; full ones marked slow).

Invariants checked in every case: no NaN/Inf, mass exactly conserved, no fluid particle out of
the tank or inside a solid (the watchdog also checks these every 10 steps and would stop the
run), density within a stated band, energy bounded - and where a piston moves, the energy
budget: the work it did equals the gain in kinetic + potential + elastic energy plus what was
dissipated, with the dissipated share near what was measured for that scene. The gain is
counted beyond what the same tank gains with its piston held at rest (`still_drift`): a lattice
of particles settling lifts the fluid's centre of mass by a fraction of a millimetre, which in
an 18 m flume is several J/m of potential energy that no piston put there.
"""

import math
from pathlib import Path

import h5py
import numpy as np
import pytest

from sphwave.particles import FLUID, MOVING
from sphwave.run import make_simulation
from sphwave.scene import load_scene
from sphwave.schedules import TimeInterval

CASES = Path(__file__).parents[1] / "cases"
A, G = 0.146, 9.81  # dam-break column width (m), gravity


def run(scene, outdir, extra=None):
    sim = make_simulation(scene, outdir, progress=False)
    p = sim.solver.particles
    mass0 = math.fsum(p.mass[p.kind == FLUID])
    for name, cb in (extra or {}).items():
        sim.callbacks[name] = cb
    sim.run()
    return sim, mass0


def assert_invariants(sim, mass0, outdir, rho_band):
    s = sim.solver
    p = s.particles
    f = p.kind == FLUID
    assert np.isfinite(p.pos).all() and np.isfinite(p.vel).all() and np.isfinite(p.rho).all()
    assert math.fsum(p.mass[f]) == mass0
    assert not s.flume.escaped(p.pos[f], s.piston_x()).any()
    with h5py.File(Path(outdir) / "timeseries.h5") as h5:
        rho_min, rho_max = h5["diagnostics/rho_min"][:], h5["diagnostics/rho_max"][:]
        work = h5["energy/piston_work"][:] if "energy" in h5 else np.zeros(1)
    rho0 = s.eos.rho0
    assert rho_min.min() > rho0 * (1 - rho_band) and rho_max.max() < rho0 * (1 + rho_band)
    return total_energy(outdir), work


def total_energy(outdir):
    """Kinetic + potential + elastic energy of the fluid, and the walls' elastic energy: the
    sum the SPH equations conserve (physics/eos.py), J/m."""
    with h5py.File(Path(outdir) / "timeseries.h5") as h5:
        d = h5["diagnostics"]
        return (d["kinetic_energy"][:] + d["potential_energy"][:] + d["elastic_energy"][:]
                + d["wall_elastic_energy"][:])


def still_drift(scene, outdir):
    """The energy the same tank gains over the same time with its piston held where it starts:
    the same particles and walls (the piston keeps its dynamic boundary), no work. Measured in
    the 18 m flume at 10 ppd: +3.3 J/m by 4 s, the fluid's centre of mass lifted by 0.09 mm as
    the lattice settles on the walls."""
    sim = make_simulation(scene, outdir, progress=False)
    sim.solver.piston.hold(0.0)  # held at its start: move_boundaries() leaves it, no power
    sim.solver.particles.vel[sim.solver.particles.kind == MOVING] = 0.0
    sim.run()
    energy = total_energy(outdir)
    return energy[-1] - energy[0]


def dissipated_fraction(energy, work, drift) -> float:
    """(W - (dE - drift)) / W: the share of the piston's work W that the tank did not keep,
    dE the gain in total energy and drift the still tank's (`still_drift`)."""
    w, de = work[-1], energy[-1] - energy[0] - drift
    assert w > 0
    return (w - de) / w


def check_piston_case(scene, outdir, dissipated, width):
    """Run a scene with a moving piston: every invariant, the density within 5 % of rho0
    (the hydrostatic compression is g h / c0^2 = 1 % at the bed, a wave adds g H / c0^2, 0.5 %
    at H/h = 0.5, a water hammer u / c0, 1.4 % at 0.2 m/s: 5 % leaves room for slamming
    peaks), and the energy budget: the dissipated share of the piston's work within `width`
    of the `dissipated` share measured for that scene (each caller says why its width)."""
    sim, mass0 = run(scene, outdir)
    energy, work = assert_invariants(sim, mass0, outdir, rho_band=0.05)
    share = dissipated_fraction(energy, work, still_drift(scene, Path(outdir) / "still"))
    assert share == pytest.approx(dissipated, abs=width), (share, work[-1])


class FrontTracker:
    """Dam-break front: the leading fluid particle's x plus dp/2 (its own extent)."""

    def __init__(self):
        self.schedule = TimeInterval(0.005)
        self.rows = []

    def __call__(self, sim):
        p = sim.solver.particles
        x = p.pos[p.kind == FLUID, 0].max() + 0.5 * sim.solver.flume.dp
        self.rows.append((sim.t * np.sqrt(2 * G / A), x / A))


def dam_break_data(t_max=3.0):
    path = Path(__file__).parents[1] / "sphwave" / "data" / "dam_break_front.csv"
    rows = [r.split(",") for r in path.read_text().splitlines() if r and r[0] != "#"][1:]
    return [(s, float(t), float(z)) for s, t, z in rows if float(t) <= t_max]


def experiments_envelope(t, data):
    """(lowest, highest) Z of the experiments in `data` at T, each interpolated between its
    own points and used only within the T it covers."""
    zs = []
    for source in {s for s, _, _ in data}:
        ts, z = np.array([(tt, zz) for s, tt, zz in data if s == source]).T
        if ts[0] <= t <= ts[-1]:
            zs.append(np.interp(t, ts, z))
    return min(zs), max(zs)


def check_dam_break_front(tracker, dp_over_a):
    """Z(T) within the spread of the two experiments, widened by dp/a + 2 % of Z, at each of
    their points with 0.5 <= T <= 3. Why: the experiments disagree by up to 8 % (at T = 2.7,
    Koshizuka & Oka 3.00, Martin & Moyce 3.24), so the band is their envelope; our front is
    the leading particle, placed on the dry bed to within one spacing (dp/a), and the points
    were digitised from published figures (about 2 %). The first instants (T < 0.5) depend on
    how fast each gate was lifted. Measured: at a/15 at most 0.032 outside the envelope; at
    a/25 up to 0.079 above it (T = 2.0, 3.4 % of Z, against a band of 0.086 there): the finer
    run, with less numerical dissipation and no bed friction, runs ahead of both."""
    front = np.array(tracker.rows)
    data = dam_break_data(t_max=np.inf)  # the envelope interpolates past T = 3
    for source, t, _ in data:
        if t < 0.5 or t > 3.0:
            continue
        lo, hi = experiments_envelope(t, data)
        ours = np.interp(t, front[:, 0], front[:, 1])
        tol = dp_over_a + 0.02 * hi
        assert lo - tol <= ours <= hi + tol, (source, t, (lo, hi), ours)


def test_dam_break_front_short(tmp_path):
    scene = load_scene(CASES / "dam_break.toml",
                       [f"resolution.dp={A / 15!r}", "time.end=0.27", "output.vtu=false"])
    tracker = FrontTracker()
    sim, mass0 = run(scene, tmp_path, {"front": tracker})
    energy, _ = assert_invariants(sim, mass0, tmp_path, rho_band=0.03)
    assert energy.max() <= energy[0] * (1 + 1e-3)  # no energy from nowhere
    check_dam_break_front(tracker, scene.resolution.dp / A)


@pytest.mark.slow
def test_dam_break_full(tmp_path):
    """a/25, through the wall impact (T ~ 3.5) and the overturning jet to T = 9.8."""
    tracker = FrontTracker()
    scene = load_scene(CASES / "dam_break.toml")
    sim, mass0 = run(scene, tmp_path, {"front": tracker})
    energy, _ = assert_invariants(sim, mass0, tmp_path, rho_band=0.1)
    assert energy.max() <= energy[0] * (1 + 1e-3)
    check_dam_break_front(tracker, scene.resolution.dp / A)


def steep_scene(*overrides):
    return load_scene(CASES / "steep_solitary_plate.toml", ["output.vtu=false", *overrides])


def test_steep_solitary_over_plate_c_short(tmp_path):
    """H/h = 0.5 (the piston strokes 0.33 m) over a plate at C: it breaks on the plate."""
    scene = steep_scene("domain.length=4.0", "plate.start=1.5", "gauges.x=[1.0,2.0]",
                        "time.end=3.5", "resolution.dp=0.02")
    # Measured 2026-12-16: 28.9 % of W = 119.0 J/m dissipated; rerun with the fluid moved by
    # 1e-12 m (round-off), 28.0 and 28.2 %: the breaking is chaotic. Width: 2 points for
    # measuring W (trapezoidal work, face pressure half a spacing in front of the piston)
    # plus five times that 0.9-point spread.
    check_piston_case(scene, tmp_path, dissipated=0.289, width=0.065)


@pytest.mark.slow
def test_steep_solitary_over_plate_c_full(tmp_path):
    """20 ppd, 18 m, to 10 s, with the walls' Lennard-Jones force the scene names (without
    it the watchdog stopped it at 7.07 s, a fluid particle sinking into the bed by the
    stopped piston's foot). Measured 2026-12-16 (Verlet density update, one copy of the
    plate's rows beside its ends; 4,222 s for both runs): density 968-1025 kg/m^3, W =
    117.1 J/m (the long-wave estimate, hydrostatic pressure on the Goring stroke, gives
    115.3), gain 80.4 J/m, the still twin's drift 2.0 J/m: 38.6 J/m (33.0 %) of W
    dissipated. Width as the short case's: 2 points for measuring W, five times the
    short case's round-off spread (0.9 points)."""
    check_piston_case(steep_scene(), tmp_path, dissipated=0.330, width=0.065)


def impulsive_scene(*overrides):
    return load_scene(CASES / "impulsive_piston.toml", ["output.vtu=false", *overrides])


def test_impulsive_piston_short(tmp_path):
    """The piston jumps to 0.2 m/s (Froude 0.14) at t = 0: a water-hammer pressure pulse
    rho c0 u ~ 2.8 kPa runs through the tank; the run must stay bounded."""
    scene = impulsive_scene("time.end=1.5", "resolution.dp=0.02")
    # Measured 2026-12-16 with the bed at the piston's foot raised to its ghost density (issue
    # 22): 14.4 % of W = 30.5 J/m dissipated; with the fluid moved by 1e-12 m, 14.39 and
    # 14.35 % (before: 16.8 % of 30.8 J/m, the bed there on continuity, clamped at rho0 after
    # the stop). Width: 2 points for measuring W plus five times that 0.07-point spread.
    check_piston_case(scene, tmp_path, dissipated=0.144, width=0.025)


@pytest.mark.slow
def test_impulsive_piston_full(tmp_path):
    """20 ppd to 6 s, with the walls' Lennard-Jones force the scene names (without it the
    watchdog stopped it at 2.63 s, a fluid particle in the piston's first column). Measured
    2026-12-16 with the bed at the piston's foot raised to its ghost density (issue 22): W =
    27.60 J/m, 12.8 % dissipated (before: W = 27.69 J/m, gain 23.45 J/m, drift 0.16 J/m,
    4.40 J/m or 15.9 %; 17.0 % before the XSPH change, 18.6 % with the seed's density
    update). Width: 2 points for measuring W, and 0.5 for round-off (five times the short
    case's spread)."""
    check_piston_case(impulsive_scene(), tmp_path, dissipated=0.128, width=0.025)


@pytest.mark.slow
def test_plate_at_free_surface_full(tmp_path):
    """The seed's wave over the plate at D (top face at the still-water level): slamming on
    the plate's edges, 10 particles per depth, to 13 s. Measured 2026-12-16 (XSPH by the
    midpoint rule, Verlet density update, one copy of the plate's rows beside its ends; 727 s
    for both runs): W = 36.62 J/m, the tank's gain 45.73 J/m of which 11.00 J/m the still
    tank's drift: 1.90 J/m (5.2 % of W) dissipated, density 993-1012 kg/m^3 (4.5 % before
    the XSPH change, 4.9 % with the seed's density update). Width: 2 points for measuring W
    and 1 for the run-to-run change seen between code versions: a tenfold over-dissipation,
    or none, fails."""
    scene = load_scene(CASES / "solitary_plate.toml", ["plate.position=D", "output.vtu=false"])
    check_piston_case(scene, tmp_path, dissipated=0.052, width=0.03)


@pytest.mark.slow
def test_long_still_water_with_plate(tmp_path):
    """30 s of still water with the plate at B, after 1 s of settling before t = 0, with
    Monaghan's artificial viscosity (alpha = 0.01, as DualSPHysics runs still water) beside the
    laminar and the walls' Lennard-Jones force: not the seed's physics (docs/validation_history.md,
    Hard cases, says so). No drift, no spurious currents above 1 % of sqrt(g h) from t = 0, no
    particle settling through the plate. Measured 2026-12-15 (Verlet density update, one copy
    of the plate's own rows beside its ends; 805 s): largest speed 0.91 % at 0.43 s, 0.14-0.90
    % after, the highest by the end walls at 15-18 s; density 1000.6-1009.4 kg/m^3 (band 2 %).
    Until the end rule changed the particles under the plate's ends burst to 1.50 % at 27.40
    s."""
    scene = load_scene(CASES / "solitary_plate.toml",
                       ["wavemaker.kind=none", "time.end=30", "time.settle=1", "output.vtu=false",
                        "physics.viscosity=laminar+artificial",
                        "physics.wall_repulsion=lennard_jones"])
    sim, mass0 = run(scene, tmp_path)
    assert_invariants(sim, mass0, tmp_path, rho_band=0.02)
    with h5py.File(tmp_path / "timeseries.h5") as h5:
        t, vmax = h5["diagnostics/time"][:], h5["diagnostics/max_speed"][:]
    assert t[0] == 0.0 and vmax.max() < 0.01 * np.sqrt(G * 0.2)
