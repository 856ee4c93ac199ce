"""The wave itself, in the default suite: a coarse solitary wave over a short plate, checked
against physics and against a stored record of the same run.

The scene (SCENE): the seed's wave (H = 0.024 m in h = 0.2 m) from the Goring piston in a
6 m flume at 10 particles per depth, gauges at x = 1, 2 and 3 m, a 0.5 m plate at B
(top face at 0.5 h) from x = 4 m, to 5 s, when the crest is at the plate's far end.

Physics (keeps the record honest): crests near H, the celerity near sqrt(g (h + H)), the
piston's work near the long-wave estimate, and the in-run plate force equal to a plain NumPy
integral of the face pressures. Regression: crest heights and times at the three gauges, the
plate force (means over 0.5 s) and the piston's work against `tests/data/wave_record.json`,
to the spread that round-off alone produces (RECORD_TOLERANCE says how it was measured).

Regenerate the record, deliberately, after a change that is meant to move the wave:

    python tests/test_wave_regression.py --write
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
from scipy.integrate import quad

from sphwave.analysis.validate import gauge_metrics
from sphwave.kernels import kernel_w
from sphwave.particles import FLUID
from sphwave.run import make_simulation
from sphwave.scene import scene_from_dict
from sphwave.schedules import TimeInterval
from sphwave.wavemakers import GoringPiston

RECORD = Path(__file__).parent / "data" / "wave_record.json"
H, DEPTH, G, RHO = 0.024, 0.2, 9.81, 1000.0
SCENE = {
    "name": "wave_regression", "domain": {"length": 6.0}, "resolution": {"dp": 0.02},
    "wavemaker": {"height": H}, "gauges": {"x": [1.0, 2.0, 3.0], "interval": 0.01},
    "plate": {"position": "B", "start": 4.0, "length": 0.5, "thickness": 0.02},
    "time": {"end": 5.0}, "output": {"interval": 1.0, "vtu": False},
}
SNAPSHOT_T = 4.5  # the crest is over the plate: the force is near its peak
FORCE_EVERY = 50  # the record keeps the plate force as means over 50 samples (0.5 s)


class Snapshot:
    """Keeps a copy of the particles and pressures at one time (a callback)."""

    def __init__(self, t: float) -> None:
        self.schedule = TimeInterval(t)
        self.state = None

    def __call__(self, sim) -> None:
        if sim.t > 0.0 and self.state is None:
            self.state = (sim.t, sim.solver.particles.copy(), sim.solver.press.copy())


def run_wave(outdir: Path, perturb: float = 0.0, seed: int = 0) -> tuple[dict, object, tuple]:
    """Run SCENE into outdir; return what the record holds, the Simulation and the snapshot
    (t, particles, pressure) at SNAPSHOT_T. `perturb` moves every fluid particle by up to
    that many metres first (the round-off study)."""
    sim = make_simulation(scene_from_dict(SCENE), outdir, progress=False)
    if perturb:
        p = sim.solver.particles
        f = p.kind == FLUID
        p.pos[f] += np.random.default_rng(seed).uniform(-perturb, perturb, (f.sum(), 2))
    snap = Snapshot(SNAPSHOT_T)
    sim.callbacks["snapshot"] = snap
    sim.run()
    metrics = gauge_metrics(outdir)
    with h5py.File(outdir / "timeseries.h5") as h5:
        blocks = (len(h5["plate/time"]) - 1) // FORCE_EVERY
        end = 1 + blocks * FORCE_EVERY
        force_t = h5["plate/time"][FORCE_EVERY:end:FORCE_EVERY]  # each block's last sample
        force = h5["plate/force_z"][1:end].reshape(blocks, FORCE_EVERY).mean(axis=1)
        work = float(h5["energy/piston_work"][-1])
    return {
        "crest_height": [g["crest_height"] for g in metrics["gauges"]],
        "crest_time": [g["crest_time"] for g in metrics["gauges"]],
        "celerity": metrics["celerity"],
        "force_time": force_t.tolist(), "force_z": force.tolist(),
        "piston_work": work, "steps": sim.steps,
    }, sim, snap.state


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    return run_wave(tmp_path_factory.mktemp("wave"))


@pytest.fixture(scope="module")
def wave(run):
    return run[0]


def test_crests_are_within_a_few_percent_of_h(wave):
    """10 particles per depth: the accuracy ladder measured crests 2.0-2.9 % above H at
    x = 2-6 m (docs/validation_history.md, "What accuracy costs in time"); 4 % leaves room for
    the shorter flume and nothing for half a wave."""
    for height in wave["crest_height"]:
        assert height / H == pytest.approx(1.0, abs=0.04)


def test_celerity_is_within_one_percent_of_theory(wave):
    """Least-squares crest speed over x = 1-3 m against sqrt(g (h + H)) = 1.4823 m/s;
    the ladder measured 0.57 % at 10 ppd over 2-6 m."""
    assert wave["celerity"] / math.sqrt(G * (DEPTH + H)) == pytest.approx(1.0, abs=0.01)


def long_wave_work() -> float:
    """The piston's work by long-wave theory: the hydrostatic force rho g (h + eta)^2 / 2 on
    the face, eta Goring's elevation at the paddle, times the paddle's speed, over the
    stroke (scipy's quad, J/m). The non-hydrostatic pressure, proportional to the paddle's
    acceleration, does work int u du/dt dt = 0 over a stroke that starts and ends at rest."""
    piston = GoringPiston(H, DEPTH, G)

    def power(t):
        return 0.5 * RHO * G * (DEPTH + piston.surface(t)) ** 2 * piston.velocity(t)

    return quad(power, 0.0, piston.duration, limit=200)[0]


def test_piston_work_matches_the_long_wave_estimate(wave):
    """Within 2 %: the energy budget's own slack for the trapezoidal work and the face
    pressure interpolated half a spacing in front of the piston (tests/test_hard_cases.py).
    Measured in the 18 m flume: 36.6 J/m against 36.63."""
    assert wave["piston_work"] == pytest.approx(long_wave_work(), rel=0.02)


def face_pressure(pos, press, vol, kern, xs, z_face, zm, x0, x1):
    """Plain first-order MLS (Dilts 1999) at the points (xs, z_face), brute force over the
    fluid that can see them: everything except the fluid across the mid-plane zm within the
    plate's x-range, which the plate hides."""
    out = np.empty(len(xs))
    across = ((pos[:, 1] - zm) * (z_face - zm) < 0) & (pos[:, 0] >= x0) & (pos[:, 0] <= x1)
    for i, x in enumerate(xs):
        d = np.array([x, z_face]) - pos
        r = np.hypot(d[:, 0], d[:, 1])
        near = (r < 2.0 * kern.h) & ~across
        w = vol[near] * np.array([kernel_w(kern, ri) for ri in r[near]])
        basis = np.column_stack([np.ones(near.sum()), d[near]])
        moments = basis.T @ (w[:, None] * basis)
        rhs = basis.T @ (w * press[near])
        out[i] = np.linalg.solve(moments, rhs)[0]
    return out


def test_plate_force_equals_an_independent_integral_of_the_face_pressures(run):
    """The in-run /plate/force_z at the snapshot against F_z = sum (p_below - p_above) dp over
    the plate's columns, with the face pressures recomputed in NumPy from the same
    particles: the same interpolation by another hand, so to round-off (1e-9)."""
    _, sim, (t, p, press) = run
    probes = sim.callbacks["plate"]
    times = probes.series.column("plate", "time")
    recorded = probes.series.column("plate", "force_z")[np.argmin(np.abs(times - t))]
    f = p.kind == FLUID
    plate, kern, dp = sim.solver.flume.plate, sim.solver.kernel, sim.solver.flume.dp
    thin, (z_below, z_above) = plate.visibility, plate.faces
    args = (p.pos[f], press[f], p.mass[f] / p.rho[f], kern, plate.columns)
    above = face_pressure(*args, z_above, thin.zm, thin.x0, thin.x1)
    below = face_pressure(*args, z_below, thin.zm, thin.x0, thin.x1)
    ours = float((below - above).sum() * dp)
    assert abs(ours) > 10.0  # N/m: the wave is over the plate, the force is not trivially 0
    assert recorded == pytest.approx(ours, rel=1e-9)


# What round-off alone changes (`round_off_spread`, measured 2026-12-16): moving every fluid
# particle by up to 1e-12 m at t = 0, as another platform's rounding would, and rerunning,
# three times, changed the crests by up to 8.9e-6 m (0.04 % of H), the crest times by up to
# 1.2 ms, the plate force's 0.5-s means by up to 5.3 N/m (particle-scale pressure noise,
# chaotic: its 0.1-s means by 10.5 N/m), the piston's work by up to 4.7e-6 J/m and the number
# of steps (9,052) by up to 4. The tolerances are five times those. On one machine the run
# repeats bit for bit (each particle sums its own neighbours in a fixed order), so the record
# only needs them elsewhere.
# Since the moving piston repels the fluid with Monaghan's force (issue 22) the piston's work,
# read from the pressure half a spacing in front of its face, is more sensitive: remeasured
# the same way, 0.044 J/m (0.12 %; the other quantities at most as before: crests 5.7e-6 m,
# times 1.4 ms, force 3.6 N/m, steps 3). A fresh compile and a cached one differ by 2.8e-4.
RECORD_TOLERANCE = {"crest_height": 4.5e-5, "crest_time": 6e-3, "force_z": 27.0,
                    "piston_work": 0.22, "steps": 20}


def test_the_wave_matches_its_stored_record(wave):
    record = json.loads(RECORD.read_text())
    for key, tol in RECORD_TOLERANCE.items():
        np.testing.assert_allclose(wave[key], record[key], rtol=0, atol=tol, err_msg=key)
    np.testing.assert_allclose(wave["force_time"], record["force_time"], rtol=0, atol=1e-9)


def round_off_spread(runs: int = 3, perturb: float = 1e-12) -> dict:
    """The largest change of each recorded quantity over `runs` runs whose fluid starts
    moved by round-off (`perturb` metres), against the unperturbed run."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        base = run_wave(Path(tmp) / "base")[0]
        spread = dict.fromkeys(RECORD_TOLERANCE, 0.0)
        for seed in range(runs):
            other = run_wave(Path(tmp) / f"p{seed}", perturb, seed)[0]
            for key in spread:
                diff = np.max(np.abs(np.subtract(other[key], base[key])))
                spread[key] = max(spread[key], float(diff))
    return spread


def write_record() -> None:
    import datetime
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        result = run_wave(Path(tmp))[0]
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True, cwd=RECORD.parent).stdout.strip()
    result["about"] = {"scene": SCENE, "written": datetime.date.today().isoformat(),
                       "on top of commit": commit or "unknown",
                       "by": "python tests/test_wave_regression.py --write"}
    RECORD.parent.mkdir(exist_ok=True)
    RECORD.write_text(json.dumps(result, indent=1) + "\n")
    print(f"wrote {RECORD}")


if __name__ == "__main__":
    if "--write" in sys.argv:
        write_record()
    elif "--spread" in sys.argv:
        print(round_off_spread())
    else:
        sys.exit(__doc__)
