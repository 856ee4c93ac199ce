"""The GPU kernels (sphwave/cuda/rates.py) against the CPU loop, under numba-cuda's simulator
(conftest.py sets NUMBA_ENABLE_CUDASIM=1; on a machine with a GPU, NUMBA_ENABLE_CUDASIM=0
runs them on it).

The patch of test_reference.py: fluid, walls, a moving piston and a thin plate, every pair
effect on. Both backends sum the same terms in the same order, the CPU loop with FMA
contraction and reassociation (jit.FASTMATH), the simulator in plain Python floats: each
rate agrees to 1e-12 of the sum of its terms' magnitudes, the round-off of ~50 float64 terms
being ~1e-14 of it."""

from __future__ import annotations

import numpy as np
import pytest

cuda = pytest.importorskip("numba.cuda")  # numba-cuda: pip install ".[cuda]"

from conftest import h5_datasets  # noqa: E402
from test_reference import G, every_effect_patch  # noqa: E402

from sphwave.cuda.rates import compute_rates_cuda  # noqa: E402
from sphwave.forces import PairData, Rates, compute_rates  # noqa: E402
from sphwave.neighbors import PairList  # noqa: E402
from sphwave.particles import FIXED, FLUID, MOVING, kind_mask  # noqa: E402
from sphwave.scheme import DensityFloor  # noqa: E402


@pytest.mark.parametrize("visc_rate", [True, False])
def test_the_gpu_rates_are_the_cpu_loops(visc_rate):
    args, pairs, kern, scheme, solids, ref = every_effect_patch()
    n = len(args[2])
    cpu = Rates(np.zeros((n, 2)), np.zeros(n), np.zeros((n, 2)), np.full(n, -1.0))
    compute_rates(*args, pairs, kern, scheme, solids, cpu, visc_rate=visc_rate)

    on = cuda.to_device
    dev = Rates(*(on(np.zeros_like(a)) for a in cpu[:3]), on(np.full(n, -1.0)))
    work = PairData(*(on(a) for a in PairData.empty(n)))
    compute_rates_cuda(*(on(a) for a in args), PairList(*(on(a) for a in pairs)), kern, scheme,
                       solids, dev, work, visc_rate=visc_rate)
    gpu = Rates(*(a.copy_to_host() for a in dev))

    fluid = args[5] == FLUID
    scales = {"acc": np.stack([ref["ax"][1], ref["az"][1]], axis=1),
              "drho": ref["drho"][1], "xsph": np.stack([ref["xu"][1], ref["xw"][1]], axis=1)}
    for name, scale in scales.items():
        c, g = getattr(cpu, name), getattr(gpu, name)
        assert np.all(np.abs(g - c) <= 1e-12 * np.maximum(scale, 1e-30)), name
    assert np.array_equal(gpu.visc_rate, cpu.visc_rate)  # whole RATE_UNITs (forces.py)
    assert (gpu.visc_rate == -1.0).all() != visc_rate  # written only when asked for
    assert np.abs(gpu.acc[fluid, 1] + G).max() > 0.0 and np.abs(gpu.drho).max() > 0.0


def test_the_gpu_rates_in_float32_are_the_cpu_loops():
    """`resolution.precision = "float32"` on the GPU: the same float32 pair data and typed
    constants (sphwave/precision.py). Each side is within 100 eps32 of the sum of a rate's
    terms' magnitudes of the exact rates of its rounded inputs (test_precision.py), so the
    two are within twice that of each other."""
    from test_precision import BOUND, _in_float32, _rates

    from sphwave.precision import pair_inputs

    args, pairs, kern, scheme, solids, ref = every_effect_patch()
    args, kern, scheme = _in_float32(args, kern, scheme)
    cpu = _rates(args, pairs, kern, scheme, solids, np.float32)
    n = len(args[2])
    on = cuda.to_device
    dev = Rates(*(on(np.zeros_like(a)) for a in cpu))
    work = PairData(*(on(a) for a in PairData.empty(n, np.float32)))
    compute_rates_cuda(*(on(a) for a in args), PairList(*(on(a) for a in pairs)),
                       *pair_inputs(kern, scheme, np.float32), solids, dev, work)
    gpu = Rates(*(a.copy_to_host() for a in dev))
    scales = {"acc": np.stack([ref["ax"][1], ref["az"][1]], axis=1),
              "drho": ref["drho"][1], "xsph": np.stack([ref["xu"][1], ref["xw"][1]], axis=1)}
    for name, scale in scales.items():
        diff = np.abs(getattr(gpu, name) - getattr(cpu, name))
        assert np.all(diff <= 2 * BOUND * np.maximum(scale, 1e-30)), name
    assert np.abs(gpu.drho).max() > 0.0


def random_state(n: int = 500, seed: int = 11):
    """Fluid, wall (FIXED) and piston particles with random positions, velocities, densities
    on both sides of rho0 (some walls below it: the floor's clamp acts) and rates."""
    rng = np.random.default_rng(seed)
    kind = rng.choice(np.array([FLUID, FIXED, MOVING], dtype=np.int8), n, p=[0.7, 0.2, 0.1])
    return dict(pos=rng.uniform(0, 1, (n, 2)), vel=rng.normal(0, 0.3, (n, 2)),
                rho=1000.0 + rng.normal(0, 3.0, n), kind=kind, acc=rng.normal(0, 5.0, (n, 2)),
                drho=rng.normal(0, 50.0, n), xsph=rng.normal(0, 0.01, (n, 2)),
                visc_rate=rng.uniform(0, 0.5, n))


@pytest.mark.parametrize("midpoint", [False, True])
def test_the_gpu_step_is_the_cpu_step(midpoint):
    """Predictor, corrector, the density's second half and the pressure: bit for bit (the
    same operations in the same order, no contraction in these loops on either side), the
    floor's clamp included."""
    from sphwave import integrate
    from sphwave.cuda import integrate as gpu
    from sphwave.physics.eos import TaitEOS, tait_pressure

    floor = DensityFloor(1000.0, kind_mask(FIXED, MOVING))
    eos = TaitEOS(1000.0, 14.0, 7.0)
    cpu = random_state()
    n = cpu["rho"].size
    cpu |= {"pos_n": np.zeros((n, 2)), "vel_n": np.zeros((n, 2)), "rho_n": np.zeros(n),
            "press": np.zeros(n)}
    dev = {k: cuda.to_device(v) for k, v in cpu.items()}  # copies: cpu's stay on the host
    order = ("pos", "vel", "rho", "kind", "acc", "drho", "xsph")
    for backend, s in ((integrate, cpu), (gpu, dev)):
        backend.predictor(*(s[k] for k in order), 1e-4, floor, s["pos_n"], s["vel_n"],
                          s["rho_n"])
        backend.corrector(*(s[k] for k in order), 1e-4, floor, s["pos_n"], s["vel_n"],
                          s["rho_n"], midpoint)
        backend.close_density(s["rho"], s["kind"], s["drho"], 1e-4, floor)
    tait_pressure(eos, cpu["rho"], cpu["press"])
    gpu.tait_pressure(eos, dev["rho"], dev["press"])
    for name in ("pos", "vel", "rho", "pos_n", "vel_n", "rho_n", "press"):
        assert np.array_equal(dev[name].copy_to_host(), cpu[name]), name
    walls = cpu["kind"] != FLUID
    assert (cpu["rho"][walls] == 1000.0).any()  # the clamp acted


def test_the_gpu_time_step_is_the_cpu_one():
    """The smallest limit, found by a reduction on the device: the same number."""
    from sphwave import integrate
    from sphwave.cuda import integrate as gpu

    s = random_state()
    s["acc"][0] = 0.0  # a fluid particle at rest has no force limit
    args = (s["acc"], s["visc_rate"], s["kind"], 0.013, 14.0, 0.2)
    on = cuda.to_device
    dt = gpu.stable_dt(*(on(a) for a in args[:3]), *args[3:], cuda.device_array(s["rho"].size))
    assert dt == integrate.stable_dt(*args)


def plate_solver():
    """A small flume with a thin plate (674 particles), ghost-node walls and the MLS filter,
    its densities disturbed so that the passes have work to do."""
    from sphwave.build import build_solver
    from sphwave.scene import load_scene

    s = build_solver(load_scene("cases/solitary_plate.toml", [
        "resolution.dp=0.04", "domain.length=2.0", "plate.start=0.8", "plate.length=0.6",
        "plate.thickness=0.04", "gauges.x=[1.0]"]))
    s.particles.rho[:] += np.random.default_rng(3).normal(0.0, 2.0, s.particles.n)
    return s


@pytest.mark.parametrize("mls", [True, False])
def test_the_gpu_density_filter_is_the_cpu_one(mls):
    """MLS and Shepard over the cell list, the plate's visibility included: bit for bit."""
    from sphwave.cuda import densities as gpu
    from sphwave.physics.filters import filter_density

    s = plate_solver()
    p, nb = s.particles, s.neighbours
    cpu = np.empty(p.n)
    filter_density(p.pos, p.rho, p.mass, p.kind, nb, s.kernel, mls, s.solids.plate, cpu)
    on = cuda.to_device
    dev = cuda.device_array(p.n)
    gpu.filter_density(on(p.pos), on(p.rho), on(p.mass), on(p.kind),
                       type(nb)(on(nb.cell), on(nb.cell_start), nb.nx, nb.nz), s.kernel, mls,
                       s.solids.plate, dev)
    assert np.array_equal(dev.copy_to_host(), cpu)
    assert not np.array_equal(cpu, p.rho)  # it filtered


@pytest.mark.parametrize("open_surface", [False, True])
def test_the_gpu_wall_densities_are_the_cpu_ones(open_surface):
    """The ghost-node reset (which walls are near the surface too) and, with the open value,
    the per-step pass over those walls: bit for bit."""
    from sphwave.cuda import densities as gpu
    from sphwave.physics.boundary import surface_density, wall_density

    s = plate_solver()
    p, walls = s.particles, s.scheme.walls._replace(open=open_surface)
    args = (s.grid, s.kernel, s.solids.plate)
    out, near = p.rho.copy(), np.zeros(p.n, dtype=np.int8)
    wall_density(p.pos, p.mirror, p.ghost, p.rho, p.mass, p.kind, s.cell_start, *args,
                 s.solids.ghosted, walls, out, near)
    on = cuda.to_device
    d_pos, d_mirror, d_rho, d_mass, d_kind, d_start = (on(a) for a in (
        p.pos, p.mirror, p.rho, p.mass, p.kind, s.cell_start))
    d_out, d_near = on(p.rho), on(np.full(p.n, 7, dtype=np.int8))
    gpu.wall_density(d_pos, d_mirror, on(p.ghost), d_rho, d_mass, d_kind, d_start, *args,
                     s.solids.ghosted, walls, d_out, d_near)
    assert np.array_equal(d_out.copy_to_host(), out)
    assert np.array_equal(d_near.copy_to_host(), near)
    assert near.sum() > 0 and not np.array_equal(out, p.rho)  # surface walls, resets

    near_walls = np.flatnonzero(near)
    out2 = p.rho.copy()
    surface_density(near_walls, p.pos, p.mirror, p.rho, p.mass, p.kind, s.cell_start, *args,
                    walls, out2)
    d_out2 = on(p.rho)
    gpu.surface_density(on(near_walls), d_pos, d_mirror, d_rho, d_mass, d_kind, d_start, *args,
                        walls, d_out2)
    assert np.array_equal(d_out2.copy_to_host(), out2)
    assert not np.array_equal(out2, p.rho)  # the open value acted


@pytest.mark.filterwarnings("ignore:divide by zero:RuntimeWarning")  # masked pairs, in Python
def test_a_run_on_the_gpu_is_the_cpu_run(tmp_path):
    """`sphwave run --device cuda` under the simulator against the CPU run: 4 steps of the
    plate scene (286 particles, the walls' reset and the filter every 2 steps, the piston
    moving), events and writers included (the state comes back for them: cuda/solver.py).
    Measured on this scene (8 steps): positions 3e-17 m and densities 8e-13 kg/m^3 apart,
    the round-off of rates that agree to 1e-12 of their scale; the bounds below leave a
    thousandfold margin and are still 1e-11 of dp and 1e-12 of rho0."""
    from sphwave.cli import main
    from sphwave.io.vtu import read_pvd, read_vtu

    case = ["cases/solitary_plate.toml", "resolution.dp=0.05", "domain.length=1.2",
            "plate.start=0.5", "plate.length=0.4", "plate.thickness=0.05", "gauges.x=[1.0]",
            "physics.filter_every=2", "output.interval=0.002", "--max-steps", "4", "-q"]
    for device in ("cpu", "cuda"):
        assert main(["run", *case, "--device", device, "-o", str(tmp_path / device)]) == 0
    series = [h5_datasets(tmp_path / d / "timeseries.h5") for d in ("cpu", "cuda")]
    assert sorted(series[0]) == sorted(series[1])
    for name, a in series[0].items():
        if a.dtype.kind in "fc":
            assert np.allclose(series[1][name], a, rtol=1e-9, atol=1e-12), name
        else:  # counts, flags, names
            assert np.array_equal(series[1][name], a), name
    (_, cpu), (_, gpu) = (read_pvd(tmp_path / d / "particles.pvd")[-1] for d in ("cpu", "cuda"))
    cpu, gpu = read_vtu(cpu), read_vtu(gpu)
    assert np.abs(gpu.pos - cpu.pos).max() < 1e-12
    assert np.abs(gpu.rho - cpu.rho).max() < 1e-9
    assert np.abs(cpu.vel).max() > 0.0  # the piston moved the water


@pytest.mark.filterwarnings("ignore:divide by zero:RuntimeWarning")  # masked pairs, in Python
def test_settling_stays_on_the_gpu(monkeypatch):
    """Damped settling (settling.py) on the GPU is the CPU's, and it damps on the device:
    the state goes up at its start and comes back at its end, and between only where the
    pair list is rebuilt on the host (before, every settling step brought it back and sent
    it up again). It fails if the damping acts on host arrays
    the device does not see, or if the Simulation brings the state back for it."""
    from sphwave.build import build_solver
    from sphwave.cuda.solver import CudaSolver
    from sphwave.scene import load_scene
    from sphwave.settling import settle

    scene = load_scene("cases/solitary_plate.toml", [
        "resolution.dp=0.05", "domain.length=1.2", "plate.start=0.5", "plate.length=0.4",
        "plate.thickness=0.05", "gauges.x=[1.0]"])
    counts = {"up": 0, "down": 0, "sorts": 0}
    upload, sync, sort = CudaSolver._upload, CudaSolver.sync_host, CudaSolver.sort

    def counted_sort(self):  # the pair list is built on the host (cuda/solver.py)
        counts["sorts"] += 1
        sort(self)

    def counted_upload(self):
        counts["up"] += 1
        upload(self)

    def counted_sync(self):
        counts["down"] += 0 if self._host_current else 1
        sync(self)

    monkeypatch.setattr(CudaSolver, "_upload", counted_upload)
    monkeypatch.setattr(CudaSolver, "sync_host", counted_sync)
    monkeypatch.setattr(CudaSolver, "sort", counted_sort)
    cpu, gpu = build_solver(scene, "cpu"), build_solver(scene, "cuda")
    for s in (cpu, gpu):
        assert settle(s, 1.0, 0.05, max_steps=6) == 6
    # up at the start and after the fluid is stopped, back at the end, and both at a sort
    assert counts["up"] == 2 + counts["sorts"] and counts["down"] == 1 + counts["sorts"]
    gpu.sync_host()
    assert np.abs(gpu.particles.pos - cpu.particles.pos).max() < 1e-12
    assert np.abs(gpu.particles.rho - cpu.particles.rho).max() < 1e-9
    assert np.abs(cpu.particles.pos - build_solver(scene).particles.pos).max() > 0.0


@pytest.mark.filterwarnings("ignore:divide by zero:RuntimeWarning")  # masked pairs, in Python
@pytest.mark.filterwarnings("ignore:overflow:RuntimeWarning")  # (r0/r)^12 of a masked pair
def test_the_gpu_checks_crest_rows_compare_each_precision(tmp_path, monkeypatch):
    """The GPU check's crest item (sphwave/cuda/check.py) on a 286-particle plate scene for
    a few steps under the simulator: one row per precision, float64 matching the CPU to its
    round-off (the run above: 1e-12), float32 within the check's own goal of 0.2 % of H."""
    import re

    from sphwave.cuda import check

    monkeypatch.setattr(check, "CREST_CASE", [
        "cases/solitary_plate.toml", "resolution.dp=0.05", "domain.length=1.2",
        "plate.start=0.5", "plate.length=0.4", "plate.thickness=0.05", "gauges.x=[1.0]",
        "gauges.interval=0.001", "time.end=0.004", "output.vtu=false"])
    rows = check.crest_rows(tmp_path, ["float64", "float32"])
    assert len(rows) == 2 and "float64" in rows[0] and "float32" in rows[1]
    diffs = [float(re.search(r"difference ([0-9.]+) % of H", r).group(1)) for r in rows]
    assert diffs[0] <= 0.001 and diffs[1] <= 0.2, rows
