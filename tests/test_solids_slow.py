"""Nothing enters a solid (marked slow): the main job and the 18 m flume at 20 ppd, read back
from their VTU files, keep every fluid particle's centre in front of every solid surface at
every output time.

The surfaces come from the scene alone, not from sphwave's geometry: the bed z = 0, the end
wall x = L, the piston's face dp/2 in front of its first column of particles (read from each
snapshot), and the plate's nominal faces, which lie on the lattice at these spacings (its top
at 0.5 h = 0.1 m and bottom 0.08 m are multiples of dp, as are its ends at 8 and 12 m).
"""

import glob
import tomllib
from pathlib import Path

import meshio
import numpy as np
import pytest

from sphwave.run import make_simulation
from sphwave.scene import load_scene

CASES = Path(__file__).parents[1] / "cases"
TOP = {"A": 0.0, "B": 0.5, "C": 0.75, "D": 1.0}


def clearances(outdir: Path) -> dict[str, float]:
    """The smallest distance (m) of any fluid centre in front of each solid surface over all
    snapshots; negative: behind it."""
    scene = tomllib.loads((outdir / "scene.resolved.toml").read_text())
    length, depth = scene["domain"]["length"], scene["domain"]["depth"]
    dp = scene["resolution"]["dp"]
    plate = scene.get("plate")
    near = {"bed": np.inf, "piston": np.inf, "end wall": np.inf, "plate": np.inf}
    for path in sorted(glob.glob(str(outdir / "particles_*.vtu"))):
        mesh = meshio.read(path)
        kind = mesh.point_data["kind"]
        x, z = mesh.points[kind == 0, 0], mesh.points[kind == 0, 2]
        face = mesh.points[kind == 2, 0].max() + 0.5 * dp
        near["bed"] = min(near["bed"], z.min())
        near["piston"] = min(near["piston"], (x - face).min())
        near["end wall"] = min(near["end wall"], (length - x).min())
        if plate is not None:
            top = TOP[plate["position"]] * depth
            x0, x1 = plate["start"], plate["start"] + plate["length"]
            bottom = top - plate["thickness"]
            # signed distance to the plate's box: outside, the Euclidean one; inside, minus
            # the depth to the nearest face
            ox = np.maximum(np.maximum(x0 - x, x - x1), 0.0)
            oz = np.maximum(np.maximum(bottom - z, z - top), 0.0)
            inner = np.minimum.reduce([x - x0, x1 - x, z - bottom, top - z])
            signed = np.where((ox == 0.0) & (oz == 0.0), -inner, np.hypot(ox, oz))
            near["plate"] = min(near["plate"], signed.min())
    return near


@pytest.mark.slow
@pytest.mark.parametrize("case, dp", [("solitary_plate.toml", 0.02),
                                      ("solitary_flume_short.toml", 0.01)])
def test_no_fluid_centre_behind_a_solid_surface(tmp_path, case, dp):
    """Measured 2026-12-16 (issue 22), closest approach in spacings: the main job at 10 ppd
    bed 0.25, piston 0.17, end wall 0.30, plate 0.29 (before the piston's foot was raised to
    its ghost density: bed -0.10, piston -0.03); the flume at 20 ppd: see
    docs/validation_history.md."""
    scene = load_scene(CASES / case, [f"resolution.dp={dp}"])
    make_simulation(scene, tmp_path, progress=False).run()
    near = clearances(tmp_path)
    print({k: round(v / dp, 3) for k, v in near.items()})
    assert all(v > 0.0 for v in near.values()), near
