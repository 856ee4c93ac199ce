"""Modified dynamic boundary (physics/boundary.py): ghost nodes and the ghost density."""

import numpy as np
import pytest

from sphwave.build import build_solver
from sphwave.geometry import mirror_offsets
from sphwave.particles import FIXED, FLUID, MOVING
from sphwave.scene import scene_from_dict

DP = 0.02


def _solver(**plate):
    data = {"name": "t", "domain": {"length": 1.0}, "resolution": {"dp": DP},
            "physics": {"boundary": "mdbc"}, "output": {"vtu": False}}
    if plate:
        data["plate"] = plate
    return build_solver(scene_from_dict(data))


def test_mirror_through_faces_and_corners():
    s = _solver()
    outline = s.flume.wet_outline()
    pts = np.array([[0.31, -0.03], [-0.01, 0.15], [1.05, 0.11], [-0.03, -0.01], [1.01, -0.05]])
    ghosts = pts + mirror_offsets(pts, outline)
    # bed, piston face and end wall mirror along the normal; the two bottom corners through
    # the corner point
    expected = [[0.31, 0.03], [0.01, 0.15], [0.95, 0.11], [0.03, 0.01], [0.99, 0.05]]
    np.testing.assert_allclose(ghosts, expected, atol=1e-12)


def test_step_faces_mirror_into_the_fluid():
    """Plate on the bed (A): every step particle's ghost lies in the fluid, outside the step."""
    s = _solver(position="A", start=0.4, length=0.2, thickness=0.04)
    p = s.particles
    x0, x1, _, _ = s.flume.plate.box
    top = s.flume.plate.faces[1]
    step = (p.kind == FIXED) & (p.pos[:, 0] >= x0 - 1e-9) & (p.pos[:, 0] <= x1 + 1e-9) \
        & (p.pos[:, 1] > 0.0)
    g = p.pos[step] + p.mirror[step]
    inside = (g[:, 0] > x0 - 0.5 * DP) & (g[:, 0] < x1 + 0.5 * DP) & (g[:, 1] < top)
    assert step.sum() > 0 and not inside.any()
    assert (g[:, 1] > 0.0).all()


def test_ghost_density_extrapolates_a_linear_field_exactly():
    """First-order consistency: with the fluid's density linear in x and z, every wall
    particle whose ghost has a full support (fluid + walls) gets the same linear field at
    its own position, to round-off; the others keep their density."""
    s = _solver()
    p = s.particles
    fluid = p.kind == FLUID
    walls = np.isin(p.kind, (FIXED, MOVING))

    def field(pos):
        return 1002.0 + 30.0 * (0.2 - pos[:, 1]) + 4.0 * pos[:, 0]

    p.rho[fluid] = field(p.pos[fluid])
    p.mass[fluid] = p.rho[fluid] * DP * DP
    before = p.rho.copy()
    s.reset_walls()  # (physics/boundary.py's wall_density, as the solver calls it)
    ghost_z = (p.pos + p.mirror)[:, 1]
    deep = walls & (ghost_z < 0.2 - 2.0 * s.kernel.h)  # full support by construction
    above = walls & (p.pos[:, 1] > 0.2 + 2.0 * s.kernel.h)  # no fluid near the ghost
    assert deep.sum() > 100
    np.testing.assert_allclose(p.rho[deep], field(p.pos[deep]), rtol=1e-12)
    assert (p.rho[above] == before[above]).all()


def test_boundary_names_the_allowed_choices():
    with pytest.raises(ValueError, match="physics.boundary"):
        scene_from_dict({"name": "t", "physics": {"boundary": "ghost"}})
