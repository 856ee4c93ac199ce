"""Effects the scene does not name are None in the solver, so their code is compiled out."""

from sphwave.build import build_solver, effects_from_scene
from sphwave.physics.boundary import ModifiedDBC
from sphwave.physics.filters import MLSFilter, ShepardFilter
from sphwave.physics.viscosity import LaminarViscosity, MonaghanArtificialViscosity
from sphwave.scene import scene_from_dict


def _effects(**physics):
    scene = scene_from_dict({"physics": physics})
    return effects_from_scene(scene, 0.026, 14.0)


def test_none_means_absent():
    e = _effects(viscosity="none", density_filter="none", xsph=0.0, density_diffusion="none",
                 boundary="dbc")
    assert all(v is None for v in e)


def test_named_effects_are_built():
    e = _effects(viscosity="laminar+artificial", density_filter="shepard", xsph=0.5,
                 density_diffusion="molteni")
    assert isinstance(e.laminar, LaminarViscosity) and e.laminar.nu == 1e-6
    assert isinstance(e.artificial, MonaghanArtificialViscosity)
    assert isinstance(e.density_filter, ShepardFilter) and e.density_filter.every == 30
    assert e.xsph.eps == 0.5 and e.diffusion.delta == 0.1
    assert isinstance(_effects().density_filter, MLSFilter)
    assert isinstance(_effects().walls, ModifiedDBC) and _effects().walls.every == 30


def test_plate_visibility_only_with_a_plate():
    no_plate = build_solver(scene_from_dict({"domain": {"length": 1.0},
                                             "resolution": {"dp": 0.04}}))
    assert no_plate.effects.plate is None
