"""Modified dynamic boundary (physics/boundary.py): ghost nodes and the ghost density."""

import numpy as np
import pytest

from sphwave.build import build_solver
from sphwave.geometry import mirror_offsets
from sphwave.particles import FIXED, FLUID, MOVING
from sphwave.scene import scene_from_dict

DP = 0.02


def _solver(wall_surface="ghost", **plate):
    data = {"name": "t", "domain": {"length": 1.0}, "resolution": {"dp": DP},
            "physics": {"boundary": "mdbc", "wall_surface": wall_surface},
            "output": {"vtu": False}}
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


def wendland(r, h):
    """Wendland C2 in 2D, written out: 7 / (4 pi h^2) (1 - q/2)^4 (2q + 1), q = r/h < 2."""
    q = r / h
    return np.where(q < 2.0, 7.0 / (4.0 * np.pi * h * h) * (1.0 - 0.5 * q) ** 4 * (2 * q + 1), 0.0)


def open_values(p, walls, h, rho0=1000.0):
    """rho0 + sum_f V_f W(g - r_f) (rho_f - rho0) at each wall's ghost, over all fluid."""
    fluid = p.kind == FLUID
    g = p.pos[walls] + p.mirror[walls]
    r = np.linalg.norm(g[:, None, :] - p.pos[fluid][None, :, :], axis=-1)
    vol = p.mass[fluid] / p.rho[fluid]
    return np.maximum(rho0 + (wendland(r, h) * vol * (p.rho[fluid] - rho0)).sum(axis=1), rho0)


def _disturbed(s, rng):
    p = s.particles
    fluid = p.kind == FLUID
    p.rho[fluid] = 1000.0 + 9.81 * (0.2 - p.pos[fluid, 1]) + rng.uniform(-2.0, 4.0, fluid.sum())
    return p


def test_walls_near_the_surface_take_the_open_ghost_value_at_resets_and_every_step():
    """The walls whose ghost's support reaches the air (sum V W < 0.9: the end walls and the
    piston above the bed's corner, up to and above the water) take rho0 + sum V W (rho - rho0)
    from the fluid at the ghost (a brute-force sum here), at a reset and, after the fluid
    has changed, again from open_surface_walls alone (the per-step pass)."""
    s = _solver()
    rng = np.random.default_rng(3)
    p = _disturbed(s, rng)
    s.reset_walls()
    near = s._near_surface == 1
    high = near & (p.pos[:, 1] > 0.2 + 2.0 * s.kernel.h)
    assert near.sum() > 20 and high.sum() > 0  # dry walls above the water are near too
    np.testing.assert_allclose(p.rho[near], open_values(p, near, s.kernel.h), rtol=1e-13)
    assert (p.rho[high] == 1000.0).all()  # no fluid at the ghost: p = 0
    p.rho[p.kind == FLUID] += 3.0
    s.open_surface_walls()
    np.testing.assert_allclose(p.rho[near], open_values(p, near, s.kernel.h), rtol=1e-13)
    assert (p.rho[near & ~high] > 1000.0).any()


def test_with_continuity_walls_near_the_surface_keep_their_own_density():
    s = _solver("continuity")
    assert not s.scheme.walls.open
    p = _disturbed(s, np.random.default_rng(3))
    p.rho[p.kind != FLUID] = 1001.5
    s.reset_walls()
    near = s._near_surface == 1
    assert near.sum() > 20 and (p.rho[near] == 1001.5).all()
